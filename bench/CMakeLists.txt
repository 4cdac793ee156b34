# bench/: speed and memory figures, each against a peer measured in the same run.
# s2f_bench holds the cases `sketch2face bench` runs (deformation, networks,
# the gesture classifier through engine/);
# the bench programs are built with S2F_BUILD_BENCH. Peers (libtorch, OpenCV
# dnn, CHOLMOD, CGAL) are optional and never linked into the product;
# bench/setup.sh installs them.
add_library(s2f_bench STATIC ${CMAKE_CURRENT_SOURCE_DIR}/deform_cases.cpp ${CMAKE_CURRENT_SOURCE_DIR}/sections.cpp)
target_include_directories(s2f_bench PUBLIC ${CMAKE_SOURCE_DIR})
# engine: the `engine` and `gesture` sections run the engine.
target_link_libraries(s2f_bench PUBLIC s2f_geom s2f_nn s2f_engine)
if(NOT S2F_BUILD_BENCH)
  return()
endif()
file(GLOB S2F_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${S2F_BENCH_SOURCES})
  include(${f})
endforeach()
