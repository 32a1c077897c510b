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
# three.js for report.html's 3D replay (Debian's libjs-three): inlined into every page, so the
# page loads nothing; the files are read when a page is written.
find_file(COLLOCO_THREE_JS three.min.js PATHS /usr/share/javascript/three
  PATH_SUFFIXES build NO_DEFAULT_PATH DOC "three.js (libjs-three) for report.html")
find_file(COLLOCO_THREE_ORBIT_CONTROLS_JS OrbitControls.js PATHS /usr/share/javascript/three
  PATH_SUFFIXES examples/js/controls NO_DEFAULT_PATH DOC "three.js OrbitControls (libjs-three)")
if(NOT COLLOCO_THREE_JS OR NOT COLLOCO_THREE_ORBIT_CONTROLS_JS)
  message(FATAL_ERROR "three.js not found (three.min.js and examples/js/controls/OrbitControls.js "
    "under /usr/share/javascript/three): install Debian's libjs-three (scripts/setup does), or "
    "set COLLOCO_THREE_JS and COLLOCO_THREE_ORBIT_CONTROLS_JS to the two files")
endif()
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/src/report/viewer.cpp APPEND PROPERTY
  COMPILE_DEFINITIONS COLLOCO_THREE_JS="${COLLOCO_THREE_JS}"
  COLLOCO_THREE_ORBIT_CONTROLS_JS="${COLLOCO_THREE_ORBIT_CONTROLS_JS}")
install(TARGETS colloco_mujoco_bridge EXPORT colloco-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
