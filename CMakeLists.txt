cmake_minimum_required(VERSION 3.22)
project(colloco VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries are static and also linked into the Python extension module (a shared object).
if(NOT DEFINED CMAKE_POSITION_INDEPENDENT_CODE)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
if(CMAKE_POSITION_INDEPENDENT_CODE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC's position-independent code otherwise assumes global functions may be interposed at
  # load time and does not inline them within a translation unit
  add_compile_options(-fno-semantic-interposition)
endif()

include(GNUInstallDirs)
set(COLLOCO_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/colloco)
set(COLLOCO_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/colloco)

option(COLLOCO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(COLLOCO_BUILD_BENCHMARKS "Build the Google Benchmark executables" ON)
option(COLLOCO_BUILD_PYTHON "Build the Python module colloco (pybind11)" ON)
set(COLLOCO_SANITIZE "" CACHE STRING "Comma-separated sanitizers, e.g. address,undefined")
option(COLLOCO_FUZZ "Build the libFuzzer targets of the readers (tests/fuzz; needs clang)" OFF)
if(COLLOCO_BUILD_PYTHON AND NOT CMAKE_POSITION_INDEPENDENT_CODE)
  message(FATAL_ERROR "COLLOCO_BUILD_PYTHON needs CMAKE_POSITION_INDEPENDENT_CODE=ON")
endif()

add_compile_options(-Wall -Wextra)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-march=x86-64-v2)
endif()
if(COLLOCO_SANITIZE)
  add_compile_options(-fsanitize=${COLLOCO_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${COLLOCO_SANITIZE})
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 reports false maybe-uninitialized warnings inside libstdc++ under the sanitizers
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()
if(COLLOCO_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "COLLOCO_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(mujoco 2.2 REQUIRED)
find_package(assimp REQUIRED)                 # mesh conversion for the MJCF export
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

add_subdirectory(optimizer)
add_subdirectory(mujoco_bridge)
add_subdirectory(scenarios)
if(COLLOCO_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(COLLOCO_FUZZ)
  # libFuzzer's coverage feedback where the readers are: the file readers and checks of the
  # optimizer library, the scenario builders, the run stages' settings, the solution reader and
  # the CLI (the fuzz targets themselves: tests/fuzz). The engine (dynamics, transcription,
  # solver) is built without it: its comparison callbacks in the numerical loops would make the
  # sanitizer suite about three times slower, and no reader decides anything there. The fuzz
  # targets link libFuzzer; every other program gets the sanitizer runtime's empty callbacks.
  set(coverage -fsanitize=fuzzer-no-link)
  target_compile_options(colloco_scenarios PRIVATE ${coverage})
  target_compile_options(colloco_run PRIVATE ${coverage})
  target_compile_options(colloco_cli PRIVATE ${coverage})
  file(GLOB readers ${PROJECT_SOURCE_DIR}/optimizer/model/*.cpp
    ${PROJECT_SOURCE_DIR}/optimizer/util/*.cpp ${PROJECT_SOURCE_DIR}/optimizer/trajectory/*.cpp
    ${PROJECT_SOURCE_DIR}/optimizer/muscle/muscle_file.cpp)
  set_source_files_properties(${readers} DIRECTORY optimizer PROPERTIES COMPILE_OPTIONS
    "${coverage}")
  set_source_files_properties(mujoco_bridge/src/solution_replay.cpp DIRECTORY mujoco_bridge
    PROPERTIES COMPILE_OPTIONS "${coverage}")
endif()

# Installation: libraries, headers, the executable, the models, a CMake package
# (find_package(colloco) → colloco::optimizer, colloco::mujoco_bridge, colloco::scenarios) and a
# pkg-config file.
install(DIRECTORY models/ DESTINATION ${COLLOCO_INSTALL_DATADIR}/models)
# the scenario files, in the same layout next to the models (their paths are relative)
install(DIRECTORY scenarios/ DESTINATION ${COLLOCO_INSTALL_DATADIR}/scenarios
  FILES_MATCHING PATTERN "*.yaml" PATTERN "builders" EXCLUDE PATTERN "cli" EXCLUDE
  PATTERN "run" EXCLUDE)
install(EXPORT colloco-targets NAMESPACE colloco:: DESTINATION ${COLLOCO_INSTALL_CMAKEDIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/colloco-config.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/colloco-config.cmake
  INSTALL_DESTINATION ${COLLOCO_INSTALL_CMAKEDIR}
  PATH_VARS COLLOCO_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/colloco-config-version.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/colloco-config.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/colloco-config-version.cmake
  DESTINATION ${COLLOCO_INSTALL_CMAKEDIR})
# relocatable: the prefix is found from the .pc file's own folder
file(RELATIVE_PATH COLLOCO_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(cmake/colloco.pc.in ${CMAKE_CURRENT_BINARY_DIR}/colloco.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/colloco.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(COLLOCO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
