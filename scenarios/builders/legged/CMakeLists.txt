# colloco::legged — builders of legged-gait optimal control problems (the quadruped trot).
file(GLOB LEGGED_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(colloco_legged STATIC ${LEGGED_SOURCES})
add_library(colloco::legged ALIAS colloco_legged)
target_include_directories(colloco_legged PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(colloco_legged PUBLIC colloco::optimizer)
