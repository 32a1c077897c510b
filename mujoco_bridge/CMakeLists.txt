# colloco::mujoco_bridge — MJCF export, replay, metrics, offscreen render, video.
file(GLOB_RECURSE BRIDGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(colloco_mujoco_bridge ${BRIDGE_SOURCES})
add_library(colloco::mujoco_bridge ALIAS colloco_mujoco_bridge)
target_include_directories(colloco_mujoco_bridge PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(colloco_mujoco_bridge PROPERTIES EXPORT_NAME mujoco_bridge)
# OSMesa before MuJoCo so that gl* calls resolve to OSMesa (see shared toolchain notes).
target_link_libraries(colloco_mujoco_bridge PUBLIC colloco::optimizer PkgConfig::OSMESA mujoco::mujoco)
# Assimp converts the meshes MuJoCo cannot read (COLLADA, ASCII STL, ...) at export time.
target_link_libraries(colloco_mujoco_bridge PRIVATE assimp::assimp)
install(TARGETS colloco_mujoco_bridge EXPORT colloco-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
