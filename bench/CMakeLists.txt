# bench/: speed and memory figures, each against a peer measured in the same run.
# Peers (libtorch, OpenCV dnn, CHOLMOD, CGAL) are optional and never linked
# into the product; bench/setup.sh installs them.
file(GLOB S2F_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${S2F_BENCH_SOURCES})
  include(${f})
endforeach()
