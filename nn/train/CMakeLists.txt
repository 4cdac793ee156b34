# nn/train: backward passes, SGD, checkpoints (training; not in the inference path).
file(GLOB S2F_NN_TRAIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# One micro-kernel file per architecture, built only for its own (as nn/ does
# for the inference kernels); gemm.cpp picks it at run time. The AVX2 one
# alone gets ISA flags.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/gemm_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
else()
  list(REMOVE_ITEM S2F_NN_TRAIN_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/gemm_avx2.cpp)
endif()
if(NOT CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  list(REMOVE_ITEM S2F_NN_TRAIN_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/gemm_neon.cpp)
endif()
add_library(s2f_nn_train STATIC ${S2F_NN_TRAIN_SOURCES})
target_link_libraries(s2f_nn_train PUBLIC s2f_nn)
