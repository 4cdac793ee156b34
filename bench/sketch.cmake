# bench/sketch_bench: sketch rendering and shape-code fit figures,
# each beside a peer measured in the same run: rendering without the
# precompute, and the generic bilinear_fit.
add_executable(sketch_bench ${CMAKE_CURRENT_LIST_DIR}/sketch_bench.cpp)
target_link_libraries(sketch_bench PRIVATE s2f_geom)
set_target_properties(sketch_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
