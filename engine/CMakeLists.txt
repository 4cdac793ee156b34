# engine: sketch state, modes, undo; calls nn/ and geom/.
file(GLOB S2F_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(s2f_engine STATIC ${S2F_ENGINE_SOURCES})
target_include_directories(s2f_engine PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(s2f_engine PUBLIC s2f_geom s2f_nn s2f_nn_train)
