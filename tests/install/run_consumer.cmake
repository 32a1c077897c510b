# Installs the build tree into a fresh prefix, builds the consumer in tests/install/consumer
# against it (only the consumer is compiled) and runs it.
# -DBUILD_DIR=<colloco build> -DSOURCE_DIR=<consumer sources> -DWORK_DIR=<scratch folder>
# -DLIBDIR=<CMAKE_INSTALL_LIBDIR> [-DPYTHON=<interpreter> -DPYTHON_DIR=<package dir in the prefix>]
# For a sanitized colloco: [-DCXX=<its compiler> -DLINK_FLAGS=<its -fsanitize=...>]
# [-DPRELOAD=<the sanitizer's shared runtime, preloaded into the interpreter>]
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}")
  endif()
  message(STATUS "${out}")
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
set(compiler_args)
if(CXX)
  list(APPEND compiler_args -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_EXE_LINKER_FLAGS=${LINK_FLAGS})
endif()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix} ${compiler_args})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/consumer ${prefix}/share/colloco)

# the pkg-config file: every required package resolves, and its include folder has the headers
find_program(PKG_CONFIG pkg-config REQUIRED)
set(ENV{PKG_CONFIG_PATH} ${prefix}/${LIBDIR}/pkgconfig)
execute_process(COMMAND ${PKG_CONFIG} --print-errors --variable=includedir colloco
  RESULT_VARIABLE rc OUTPUT_VARIABLE includedir ERROR_VARIABLE err OUTPUT_STRIP_TRAILING_WHITESPACE)
execute_process(COMMAND ${PKG_CONFIG} --print-errors --cflags --libs colloco
  RESULT_VARIABLE rc2 OUTPUT_VARIABLE flags ERROR_VARIABLE err2)
if(NOT rc EQUAL 0 OR NOT rc2 EQUAL 0 OR NOT EXISTS ${includedir}/colloco/model/model.hpp)
  message(FATAL_ERROR "pkg-config colloco: ${err}${err2} (includedir '${includedir}')")
endif()
message(STATUS "pkg-config colloco: ${flags}")

# the installed Python package imports (when the module is built)
if(PYTHON)
  set(ENV{PYTHONPATH} ${prefix}/${PYTHON_DIR}/..)
  set(preload)
  if(PRELOAD)
    # without LeakSanitizer in the interpreter: CPython does not free its own objects at exit
    set(preload ${CMAKE_COMMAND} -E env LD_PRELOAD=${PRELOAD} ASAN_OPTIONS=detect_leaks=0)
  endif()
  run(${preload} ${PYTHON} -c "import colloco\nprint('import colloco from', colloco.__file__)")
endif()
