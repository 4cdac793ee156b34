cmake_minimum_required(VERSION 3.18)
project(sketch2face LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Baseline x86-64 everywhere; SIMD kernels get their ISA flags per file (nn/)
# and are chosen at run time, so one binary runs on AVX-512, AVX2 and older CPUs.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_C_FLAGS_RELEASE "-O3 -DNDEBUG")

option(S2F_BUILD_TESTS "Build the tests" ON)
option(S2F_BUILD_BENCH "Build the benchmarks" ON)
option(S2F_BENCH_PEERS "Build the peer benchmarks (libtorch, OpenCV, CHOLMOD, CGAL) if installed" OFF)
option(S2F_FUZZ "The sanitizer build: clang, ASan + UBSan, libFuzzer targets (scripts/test_sanitized.sh)" OFF)
# Developers sharing a working tree: leave half-written files out of a build.
set(S2F_EXCLUDE_SOURCES "" CACHE STRING "Regex of source files to leave out (development)")

if(S2F_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "S2F_FUZZ needs clang (tests/fuzz/run_fuzz.sh configures such a side build)")
  endif()
  # Every library instrumented for libFuzzer, ASan and UBSan with
  # float-cast-overflow (a NaN or huge double converted to int, which UBSan's
  # "undefined" leaves out); -fno-sanitize-recover: a report aborts, so the
  # test that triggered it fails instead of scrolling by.
  # -O1: ASan at -O3 on the Eigen-heavy geometry more than doubles build time.
  # Line tables only: a report's stack still names file and line, and the
  # build is a fifth faster than with full debug information.
  set(CMAKE_CXX_FLAGS_RELEASE "-O1 -DNDEBUG")
  set(CMAKE_C_FLAGS_RELEASE "-O1 -DNDEBUG")
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow
                      -fno-sanitize-recover=all -fno-omit-frame-pointer -gline-tables-only)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # every JSON read and write (base/json_strict.h)

# Where the checkout lives is compiled into base/source_dirs.cpp only.

add_subdirectory(base)
add_subdirectory(geom)
add_subdirectory(nn)
add_subdirectory(engine)
add_subdirectory(bench)
add_subdirectory(ui)
if(S2F_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(S2F_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
