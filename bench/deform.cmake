# bench/deform_bench: our prefactored Laplacian deformation figures.
# bench/deform_peers: the same case beside CHOLMOD's supernodal Cholesky and
# CGAL's Surface_mesh_deformation (bench/setup_deform.sh installs them). The
# peers program is built only when a peer is found and never linked into
# sketch2face or any s2f_* library.
add_executable(deform_bench ${CMAKE_CURRENT_LIST_DIR}/deform_bench.cpp)
target_link_libraries(deform_bench PRIVATE s2f_bench)
set_target_properties(deform_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(S2F_BENCH_PEERS)
  find_path(S2F_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
  find_library(S2F_CHOLMOD_LIBRARY cholmod)
  find_package(CGAL QUIET)
endif()
if(S2F_BENCH_PEERS AND ((S2F_CHOLMOD_INCLUDE_DIR AND S2F_CHOLMOD_LIBRARY) OR CGAL_FOUND))
  add_executable(deform_peers ${CMAKE_CURRENT_LIST_DIR}/deform_peers.cpp)
  target_link_libraries(deform_peers PRIVATE s2f_bench)
  if(S2F_CHOLMOD_INCLUDE_DIR AND S2F_CHOLMOD_LIBRARY)
    target_compile_definitions(deform_peers PRIVATE S2F_HAVE_CHOLMOD)
    target_include_directories(deform_peers SYSTEM PRIVATE ${S2F_CHOLMOD_INCLUDE_DIR})
    target_link_libraries(deform_peers PRIVATE ${S2F_CHOLMOD_LIBRARY})
  endif()
  if(CGAL_FOUND)
    include(CGAL_Eigen3_support)
    target_compile_definitions(deform_peers PRIVATE S2F_HAVE_CGAL)
    target_link_libraries(deform_peers PRIVATE CGAL::CGAL CGAL::Eigen3_support)
  endif()
  set_target_properties(deform_peers PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  message(STATUS "deform_peers: CHOLMOD ${S2F_CHOLMOD_LIBRARY}, CGAL ${CGAL_FOUND}")
else()
  message(STATUS "deform_peers: not built (bench/run_deform.sh installs the peers and sets S2F_BENCH_PEERS=ON)")
endif()
