# colloco::humanoid — builder of the humanoid walk (6-D flat-foot contact, mirror periodicity).
file(GLOB HUMANOID_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(colloco_humanoid STATIC ${HUMANOID_SOURCES})
add_library(colloco::humanoid ALIAS colloco_humanoid)
target_include_directories(colloco_humanoid PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(colloco_humanoid PUBLIC colloco::optimizer colloco::legged)
