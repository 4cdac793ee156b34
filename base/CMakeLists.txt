# base: what every library shares (random numbers, files, hashes, threads,
# timing, CPU features, strict JSON). Depends on the C++ library, threads and
# nlohmann-json (header only).
file(GLOB S2F_BASE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(s2f_base STATIC ${S2F_BASE_SOURCES})
target_include_directories(s2f_base PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(s2f_base PUBLIC Threads::Threads nlohmann_json::nlohmann_json)
# Only this file sees the paths (see source_dirs.h).
set_source_files_properties(source_dirs.cpp PROPERTIES COMPILE_DEFINITIONS
  "S2F_SOURCE_DIR=\"${CMAKE_SOURCE_DIR}\";S2F_BINARY_DIR=\"${CMAKE_BINARY_DIR}\"")
