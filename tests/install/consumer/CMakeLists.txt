# An out-of-tree program built against an installed colloco (find_package(colloco)).
cmake_minimum_required(VERSION 3.22)
project(colloco_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(colloco 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE colloco::scenarios colloco::mujoco_bridge colloco::optimizer)
target_compile_definitions(consumer PRIVATE COLLOCO_MODELS_DIR="${COLLOCO_MODELS_DIR}")
