# ui: front ends. cli/ is the `sketch2face` binary, a thin layer over engine/.
file(GLOB S2F_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(sketch2face ${S2F_CLI_SOURCES})
target_link_libraries(sketch2face PRIVATE s2f_offline s2f_bench)
set_target_properties(sketch2face PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
