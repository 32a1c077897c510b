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

# Test folders whose tests run the `colloco` binary (the others need only the libraries).
set(COLLOCO_CLI_TEST_FOLDERS cli mujoco scenarios render gaits hardening)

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
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

foreach(folder model dynamics muscle collocation mirror contact cli mujoco scenarios render gaits
    hardening)
  colloco_test_folder(${folder})
endforeach()

# A disk that fills up, for the hardening tests (LD_PRELOAD; see full_disk_shim.cpp).
add_library(colloco_full_disk_shim MODULE ${CMAKE_CURRENT_SOURCE_DIR}/hardening/full_disk_shim.cpp)
target_link_libraries(colloco_full_disk_shim PRIVATE ${CMAKE_DL_LIBS})
add_dependencies(hardening_tests colloco_full_disk_shim)
target_compile_definitions(hardening_tests PRIVATE
  COLLOCO_FULL_DISK_SHIM="$<TARGET_FILE:colloco_full_disk_shim>")

if(COLLOCO_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
