# nn/: weights file, kernels (ref/, avx2/, avx512/, neon/), networks. No ML runtime.
file(GLOB S2F_NN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/ref/*.cpp)
# The kernel sets of the target architecture only (nn/dispatch.cpp holds the
# tables of the same ones): avx2/ + avx512/ on x86-64, neon/ on aarch64, the
# scalar reference alone elsewhere.
set(S2F_NN_ISA_SOURCES "")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  file(GLOB S2F_NN_AVX2 CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/avx2/*.cpp)
  file(GLOB S2F_NN_AVX512 CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/avx512/*.cpp)
  # ISA flags per file only: the rest of the binary stays baseline x86-64 and the
  # kernel set is chosen at run time (nn/dispatch.cpp).
  set_source_files_properties(${S2F_NN_AVX2} PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-mf16c")
  set_source_files_properties(${S2F_NN_AVX512} PROPERTIES COMPILE_OPTIONS
    "-mavx512f;-mavx512bw;-mavx512vl;-mavx512dq;-mfma;-mf16c;-mavx2;$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
  # (gcc 12 warns falsely inside its own _mm512_reduce_add_ps.)
  # The VNNI int8 kernels add vpdpbusd; dispatch.cpp picks them only where the
  # CPU has it.
  file(GLOB S2F_NN_AVX512_VNNI CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/avx512/*_vnni.cpp)
  set_source_files_properties(${S2F_NN_AVX512_VNNI} PROPERTIES COMPILE_OPTIONS
    "-mavx512f;-mavx512bw;-mavx512vl;-mavx512dq;-mavx512vnni;-mfma;-mf16c;-mavx2;$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
  list(APPEND S2F_NN_ISA_SOURCES ${S2F_NN_AVX2} ${S2F_NN_AVX512})
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  # Advanced SIMD is baseline ARMv8-A: no flags, the whole binary may use it.
  file(GLOB S2F_NN_NEON CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/neon/*.cpp)
  # The dot-product int8 kernels (sdot, ARMv8.2): their file only, chosen at
  # run time from HWCAP_ASIMDDP (dispatch.cpp).
  file(GLOB S2F_NN_NEON_DOT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/neon/*_dot.cpp)
  set_source_files_properties(${S2F_NN_NEON_DOT} PROPERTIES COMPILE_OPTIONS "-march=armv8.2-a+dotprod")
  list(APPEND S2F_NN_ISA_SOURCES ${S2F_NN_NEON})
endif()
add_library(s2f_nn STATIC ${S2F_NN_SOURCES} ${S2F_NN_ISA_SOURCES})
target_include_directories(s2f_nn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(s2f_nn PUBLIC s2f_base)

# Loader fuzz target (S2F_FUZZ: clang, the whole tree already instrumented
# with fuzzer-no-link, so the library is linked, not compiled again).
if(S2F_FUZZ)
  add_executable(fuzz_weights ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_weights.cpp)
  target_compile_options(fuzz_weights PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_weights PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_weights PRIVATE s2f_nn)
endif()
if(TARGET fuzz_weights AND S2F_BUILD_TESTS AND S2F_FUZZ)
  # Bounded fuzzing as a test of the sanitizer build (scripts/test_sanitized.sh).
  # This directory is configured before the top level's enable_testing(), hence ours.
  enable_testing()
  add_test(NAME nn/fuzz_weights COMMAND sh ${CMAKE_SOURCE_DIR}/tests/fuzz/run_fuzz.sh fuzz_weights 20
           $<TARGET_FILE:fuzz_weights>)
endif()
add_subdirectory(train)
