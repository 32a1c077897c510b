# colloco::optimizer — dynamics, muscles, OCP, collocation, Ipopt, shooting. No MuJoCo here.
file(GLOB_RECURSE OPTIMIZER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/model/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dynamics/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/muscle/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ocp/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/collocation/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/nlp/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/shooting/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/trajectory/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/util/*.cpp)
add_library(colloco_optimizer ${OPTIMIZER_SOURCES})
add_library(colloco::optimizer ALIAS colloco_optimizer)
target_include_directories(colloco_optimizer PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(colloco_optimizer PROPERTIES EXPORT_NAME optimizer)
install(TARGETS colloco_optimizer EXPORT colloco-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
target_link_libraries(colloco_optimizer
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json yaml-cpp
  PRIVATE urdfdom::urdfdom_model console_bridge::console_bridge PkgConfig::IPOPT)
# TinyXML (the parser urdfdom uses): the URDF check reads the document before urdfdom does
find_path(TINYXML_INCLUDE_DIR tinyxml.h REQUIRED)
find_library(TINYXML_LIBRARY tinyxml REQUIRED)
target_include_directories(colloco_optimizer PRIVATE ${TINYXML_INCLUDE_DIR})
target_link_libraries(colloco_optimizer PRIVATE ${TINYXML_LIBRARY})
