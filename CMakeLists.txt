cmake_minimum_required(VERSION 3.22)
project(colloco VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(COLLOCO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(COLLOCO_BUILD_BENCHMARKS "Build the Google Benchmark executables" ON)
set(COLLOCO_SANITIZE "" CACHE STRING "Comma-separated sanitizers, e.g. address,undefined")

add_compile_options(-Wall -Wextra)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-march=x86-64-v2)
endif()
if(COLLOCO_SANITIZE)
  # GCC 12 reports false maybe-uninitialized warnings inside libstdc++ under the sanitizers
  add_compile_options(-fsanitize=${COLLOCO_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all
                      -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=${COLLOCO_SANITIZE})
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(mujoco 2.2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

add_subdirectory(optimizer)
add_subdirectory(mujoco_bridge)
add_subdirectory(scenarios)

if(COLLOCO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
