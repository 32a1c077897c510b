# colloco::scenarios — scenario files to optimal control problems (the builders).
file(GLOB SCENARIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/builders/*.cpp)
add_library(colloco_scenarios ${SCENARIO_SOURCES})
add_library(colloco::scenarios ALIAS colloco_scenarios)
target_include_directories(colloco_scenarios PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/builders/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(colloco_scenarios PROPERTIES EXPORT_NAME scenarios)
target_link_libraries(colloco_scenarios PUBLIC colloco::optimizer yaml-cpp nlohmann_json::nlohmann_json)

# colloco::run — the stages of `colloco run` after the solve (replay with the scenario's settings,
# validation), shared by the CLI and the Python module.
file(GLOB RUN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/run/*.cpp)
add_library(colloco_run ${RUN_SOURCES})
add_library(colloco::run ALIAS colloco_run)
target_include_directories(colloco_run PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/run/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(colloco_run PROPERTIES EXPORT_NAME run)
target_link_libraries(colloco_run PUBLIC colloco::scenarios colloco::mujoco_bridge)

# Bullet's inverse dynamics and mass matrix on a colloco Model (double precision), for
# `colloco bench dynamics` and tests/bullet only: a benchmark dependency the libraries do not use.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_library(BULLET_INVERSE_DYNAMICS_LIBRARY BulletInverseDynamics-float64 REQUIRED)
add_library(colloco_bullet STATIC ${CMAKE_CURRENT_SOURCE_DIR}/bullet/bullet_dynamics.cpp)
target_include_directories(colloco_bullet PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bullet)
target_link_libraries(colloco_bullet PUBLIC colloco::optimizer
  PRIVATE PkgConfig::BULLET ${BULLET_INVERSE_DYNAMICS_LIBRARY})

# The `colloco` command-line program.
# The commands are a static library (not installed) so that the fuzz targets and the tests can
# call the same readers the program uses; the program is main.cpp on top of it.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
list(REMOVE_ITEM CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
add_library(colloco_cli STATIC ${CLI_SOURCES})
target_link_libraries(colloco_cli PUBLIC colloco::run colloco::scenarios colloco::optimizer
  colloco::mujoco_bridge CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp
  PRIVATE colloco_bullet)
target_compile_definitions(colloco_cli PRIVATE COLLOCO_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_include_directories(colloco_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
add_executable(colloco ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
target_link_libraries(colloco PRIVATE colloco_cli)
set_target_properties(colloco PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

install(TARGETS colloco_scenarios colloco_run EXPORT colloco-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY builders/include/ run/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS colloco RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
