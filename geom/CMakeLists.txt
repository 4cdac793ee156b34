# geom: meshes, faces (ICT loader, database, bilinear model), sketches and
# deformation, one concept per file in mesh/, face/, sketch/, deform/.
# Knows nothing of nn/ or ui/.
file(GLOB S2F_GEOM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
if(S2F_EXCLUDE_SOURCES)
  list(FILTER S2F_GEOM_SOURCES EXCLUDE REGEX "${S2F_EXCLUDE_SOURCES}")
endif()
# ARAP's polar kernels: every build gives the same bits only without
# contraction (arap_polar.h); the x86 ones carry their ISA flags alone.
file(GLOB S2F_GEOM_POLAR CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/deform/arap_polar*.cpp)
set_source_files_properties(${S2F_GEOM_POLAR} PROPERTIES COMPILE_OPTIONS "-ffp-contract=off"
                            SKIP_PRECOMPILE_HEADERS ON)
# The Gram matrix's kernels too (gram_matrix.h): products and sums rounded on their own.
file(GLOB S2F_GEOM_GRAM CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/face/gram_matrix*.cpp)
set_source_files_properties(${S2F_GEOM_GRAM} PROPERTIES COMPILE_OPTIONS "-ffp-contract=off"
                            SKIP_PRECOMPILE_HEADERS ON)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/deform/arap_polar_avx2.cpp PROPERTIES
                              COMPILE_OPTIONS "-ffp-contract=off;-mavx2;-mfma")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/deform/arap_polar_avx512.cpp PROPERTIES
                              COMPILE_OPTIONS "-ffp-contract=off;-mavx512f;-mavx512dq;-mfma;$<$<CXX_COMPILER_ID:GNU>:-Wno-uninitialized;-Wno-maybe-uninitialized>")
  # (gcc 12 warns falsely inside its own _mm512_sqrt_pd.)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/deform/arap_rows_avx2.cpp PROPERTIES
                              COMPILE_OPTIONS "-mavx2;-mfma" SKIP_PRECOMPILE_HEADERS ON)
endif()
add_library(s2f_geom STATIC ${S2F_GEOM_SOURCES})
target_include_directories(s2f_geom PUBLIC ${CMAKE_SOURCE_DIR})
target_include_directories(s2f_geom SYSTEM PRIVATE /usr/include/stb)
target_link_libraries(s2f_geom PUBLIC s2f_base Eigen3::Eigen nlohmann_json::nlohmann_json)
# Eigen dominates compile time on a 2-core machine: parse it once.
target_precompile_headers(s2f_geom PRIVATE <Eigen/Core> <Eigen/Dense> <Eigen/Sparse> <vector> <string>)
