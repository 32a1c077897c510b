find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per module folder; data paths come from compile definitions.
set(COLLOCO_TEST_DEFS
  COLLOCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COLLOCO_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  COLLOCO_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  COLLOCO_BINARY="$<TARGET_FILE:colloco>")

# Shared test helpers, compiled once (an object library, so the operator-new counter is always
# linked in).
file(GLOB COLLOCO_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(colloco_test_support OBJECT ${COLLOCO_TEST_SUPPORT})
target_include_directories(colloco_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(colloco_test_support PUBLIC colloco::optimizer colloco::mujoco_bridge)
target_compile_definitions(colloco_test_support PRIVATE ${COLLOCO_TEST_DEFS})

# With AddressSanitizer, the Python interpreter (not built with it) loads the sanitized module
# only with the sanitizer's shared runtime preloaded (LD_PRELOAD). The colloco binary carries the
# runtime itself and refuses a second one: tests/python/conftest.py starts it without LD_PRELOAD.
# LeakSanitizer is off in these processes: CPython does not free its own objects at exit, and
# every report would be the interpreter's (colloco's code is leak-checked by the C++ suites).
set(COLLOCO_PYTHON_SANITIZER_ENV)
if(COLLOCO_SANITIZE MATCHES "address")
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    set(runtime libclang_rt.asan-x86_64.so)
  else()
    set(runtime libasan.so)
  endif()
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${runtime}
    OUTPUT_VARIABLE COLLOCO_ASAN_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(COLLOCO_PYTHON_SANITIZER_ENV "LD_PRELOAD=${COLLOCO_ASAN_RUNTIME};ASAN_OPTIONS=detect_leaks=0")
endif()

# Test folders whose tests run the `colloco` binary (the others need only the libraries).
set(COLLOCO_CLI_TEST_FOLDERS cli mujoco scenarios render gaits hardening robustness)

function(colloco_test_folder folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  set(target ${folder}_tests)
  add_executable(${target} ${sources})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE colloco_test_support colloco::optimizer
    colloco::scenarios colloco::mujoco_bridge GTest::gtest_main urdfdom::urdfdom_model yaml-cpp)
  target_compile_definitions(${target} PRIVATE ${COLLOCO_TEST_DEFS})
  if(folder IN_LIST COLLOCO_CLI_TEST_FOLDERS)
    add_dependencies(${target} colloco)  # these tests run the colloco binary
  endif()
  # Tests named *Chromium* start a headless browser (software WebGL, a few seconds of both
  # cores): they hold the "chromium" lock so that ctest -j runs one at a time, and carry the
  # label "chromium" (ctest -L chromium / -LE chromium).
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Chromium*"
    PROPERTIES TIMEOUT 600)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 TEST_FILTER "*Chromium*"
    PROPERTIES TIMEOUT 600 RESOURCE_LOCK chromium LABELS chromium)
endfunction()

foreach(folder model dynamics muscle collocation mirror contact cli mujoco scenarios render gaits
    hardening robustness bullet)
  colloco_test_folder(${folder})
endforeach()

# Bullet's inverse dynamics and mass matrix against colloco's (the peer of bench dynamics).
target_link_libraries(bullet_tests PRIVATE colloco_bullet)

# The robustness tests also summarize hand-made sweep documents (colloco::run), and the bench
# test expects `colloco bench` to refuse Debug builds.
target_link_libraries(robustness_tests PRIVATE colloco::run)
target_compile_definitions(robustness_tests PRIVATE COLLOCO_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
# The render tests check the video frames and filmstrip times that colloco::run makes, and build
# the run's figures and report.html as `colloco run` does (scenarios/cli/run_figures.hpp,
# run_page.hpp).
target_link_libraries(render_tests PRIVATE colloco::run colloco_cli)

# `cmake --install` into a scratch prefix, then an out-of-tree consumer built against it (and
# the installed Python package imported).
set(COLLOCO_CONSUMER_PYTHON_ARGS)
if(COLLOCO_BUILD_PYTHON)
  set(COLLOCO_CONSUMER_PYTHON_ARGS -DPYTHON=${Python_EXECUTABLE}
    -DPYTHON_DIR=${COLLOCO_PYTHON_INSTALL_DIR})
endif()
# A sanitized build's libraries need the sanitizer runtime: the consumer is then built with the
# same compiler and linked with the same -fsanitize, and the interpreter gets the runtime
# preloaded (see COLLOCO_PYTHON_SANITIZER_ENV).
set(COLLOCO_CONSUMER_SANITIZER_ARGS)
if(COLLOCO_SANITIZE)
  set(COLLOCO_CONSUMER_SANITIZER_ARGS -DCXX=${CMAKE_CXX_COMPILER}
    -DLINK_FLAGS=-fsanitize=${COLLOCO_SANITIZE} -DPRELOAD=${COLLOCO_ASAN_RUNTIME})
endif()
add_test(NAME install_consumer COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
  -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
  -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
  ${COLLOCO_CONSUMER_PYTHON_ARGS} ${COLLOCO_CONSUMER_SANITIZER_ARGS}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)

if(COLLOCO_BUILD_PYTHON)
  # pytest with the build tree's package first on the path; the interpreter the module is for
  add_test(NAME python_tests COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_tests PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;COLLOCO_BINARY=$<TARGET_FILE:colloco>;COLLOCO_SOURCE_DIR=${PROJECT_SOURCE_DIR};${COLLOCO_PYTHON_SANITIZER_ENV}")
endif()

# A disk that fills up, for the hardening tests (LD_PRELOAD; see full_disk_shim.cpp).
add_library(colloco_full_disk_shim MODULE ${CMAKE_CURRENT_SOURCE_DIR}/hardening/full_disk_shim.cpp)
target_link_libraries(colloco_full_disk_shim PRIVATE ${CMAKE_DL_LIBS})
add_dependencies(hardening_tests colloco_full_disk_shim)
target_compile_definitions(hardening_tests PRIVATE
  COLLOCO_FULL_DISK_SHIM="$<TARGET_FILE:colloco_full_disk_shim>")

# libFuzzer targets of the readers and the regression runs of their inputs
add_subdirectory(fuzz)

if(COLLOCO_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
