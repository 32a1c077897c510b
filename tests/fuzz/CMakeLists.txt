# Fuzz targets of colloco's readers (one per reader, *_fuzz.cpp) and their regression runs.
#
# Every target is an object library linked twice:
#   fuzz_<name>_replay  with driver.cpp: runs given inputs once (any build); the test
#                       fuzz_<name>_regressions runs it on all of the target's inputs;
#   fuzz_<name>         with libFuzzer (COLLOCO_FUZZ=ON, clang): what scripts/fuzz runs.
# <name>.inputs in this build folder lists the target's inputs, one a line: the shipped files of
# its kind (models/, scenarios/, tests/data/), seeds/<name>/ (for kinds of which none or few are
# shipped) and regressions/<name>/ (inputs that once crashed a reader or got a wrong error).
# scripts/fuzz starts each target from a copy of these.

# The folder the scenario and solution targets resolve relative paths against: "../models",
# "../../models" and "../../../models" all lead to models/ from it, as they do from the shipped
# scenario files' folders (and "../bad_urdf" to tests/data/bad_urdf).
set(tree ${CMAKE_CURRENT_BINARY_DIR}/tree)
foreach(level "" /a /a/b)
  file(MAKE_DIRECTORY ${tree}${level})
  foreach(link models scenarios)
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${link} ${tree}${level}/${link} SYMBOLIC)
  endforeach()
endforeach()
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/tests/data/bad_urdf ${tree}/a/b/bad_urdf SYMBOLIC)
file(MAKE_DIRECTORY ${tree}/a/b/c)

add_library(colloco_fuzz_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_support.cpp)
target_compile_definitions(colloco_fuzz_support PRIVATE COLLOCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COLLOCO_FUZZ_SCENARIO_DIR="${tree}/a/b/c")

# The shipped inputs of each target: valid ones (each must read: fuzz_<name>_regressions checks
# that at least that many reader calls return) and others (tests/data: each a clean error).
set(src ${PROJECT_SOURCE_DIR})
set(valid_urdf ${src}/models/*/*.urdf)
set(other_urdf ${src}/tests/data/bad_urdf/*.urdf)
set(valid_scenario ${src}/scenarios/*.yaml ${src}/scenarios/examples/*.yaml)
set(other_scenario ${src}/tests/data/scenarios/*.yaml ${src}/tests/data/replay/*.yaml)
set(valid_actuators ${src}/models/*/actuators.yaml)
set(valid_muscles ${src}/models/*/muscles.yaml)
set(valid_reference ${src}/models/*/*.csv)

file(GLOB targets CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(source ${targets})
  get_filename_component(name ${source} NAME_WE)
  string(REGEX REPLACE "_fuzz$" "" name ${name})
  add_library(colloco_fuzz_${name} OBJECT ${source})
  target_link_libraries(colloco_fuzz_${name} PUBLIC colloco_fuzz_support colloco_cli)
  target_include_directories(colloco_fuzz_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  if(COLLOCO_FUZZ)
    target_compile_options(colloco_fuzz_${name} PRIVATE -fsanitize=fuzzer-no-link)
  endif()

  add_executable(fuzz_${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/driver.cpp)
  target_link_libraries(fuzz_${name}_replay PRIVATE colloco_fuzz_${name})
  if(COLLOCO_FUZZ)
    add_executable(fuzz_${name})
    target_link_libraries(fuzz_${name} PRIVATE colloco_fuzz_${name})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()

  # the seeds (tests/fuzz/seeds/<name>) are valid inputs too
  file(GLOB valid CONFIGURE_DEPENDS ${valid_${name}} ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name}/*)
  file(GLOB inputs CONFIGURE_DEPENDS ${valid_${name}} ${other_${name}}
    ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name}/* ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}/*)
  list(LENGTH valid valid_count)
  list(SORT inputs)
  list(JOIN inputs "\n" lines)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${name}.inputs "${lines}\n")
  add_test(NAME fuzz_${name}_regressions COMMAND fuzz_${name}_replay
    --expect-read=${valid_count} @${CMAKE_CURRENT_BINARY_DIR}/${name}.inputs)
  set_tests_properties(fuzz_${name}_regressions PROPERTIES TIMEOUT 600)
endforeach()
