# geom: meshes, faces (ICT loader, database, bilinear model), sketches and
# deformation, one concept per file in mesh/, face/, sketch/, deform/.
# Knows nothing of nn/ or ui/.
file(GLOB S2F_GEOM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
if(S2F_EXCLUDE_SOURCES)
  list(FILTER S2F_GEOM_SOURCES EXCLUDE REGEX "${S2F_EXCLUDE_SOURCES}")
endif()
add_library(s2f_geom STATIC ${S2F_GEOM_SOURCES})
target_include_directories(s2f_geom PUBLIC ${CMAKE_SOURCE_DIR})
target_include_directories(s2f_geom SYSTEM PRIVATE /usr/include/stb)
target_link_libraries(s2f_geom PUBLIC s2f_base Eigen3::Eigen nlohmann_json::nlohmann_json)
# Eigen dominates compile time on a 2-core machine: parse it once.
target_precompile_headers(s2f_geom PRIVATE <Eigen/Core> <Eigen/Dense> <Eigen/Sparse> <vector> <string>)
