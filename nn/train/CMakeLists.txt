# nn/train: backward passes, SGD, checkpoints (training; not in the inference path).
file(GLOB S2F_NN_TRAIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The AVX2 micro-kernel alone gets ISA flags; gemm.cpp picks it at run time.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/gemm_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
add_library(s2f_nn_train STATIC ${S2F_NN_TRAIN_SOURCES})
target_link_libraries(s2f_nn_train PUBLIC s2f_nn)
