// Single-precision GEMM for training: C = alpha * op(A) * op(B) + beta * C,
// row-major, op(A) M x K, op(B) K x N, `ta`/`tb` read A/B transposed.
// Blocked and packed (BLIS-style panels), one micro-kernel per ISA chosen once
// at start-up (AVX2+FMA on x86-64 when the CPU has it, NEON on aarch64, else
// the scalar one). Single
// threaded: the trainer splits the batch across threads instead.
#pragma once

namespace s2f::nn::train {

enum class GemmIsa { scalar = 0, avx2 = 1, neon = 2 };

// Best available, or forced by S2F_ISA=scalar at start-up.
GemmIsa gemm_isa_best();
bool gemm_isa_available(GemmIsa i);
const char* gemm_isa_name(GemmIsa i);

void sgemm(bool ta, bool tb, int M, int N, int K, float alpha, const float* A, int lda,
           const float* B, int ldb, float beta, float* C, int ldc);
// The same with a chosen micro-kernel (tests compare them).
void sgemm_isa(GemmIsa isa, bool ta, bool tb, int M, int N, int K, float alpha, const float* A,
               int lda, const float* B, int ldb, float beta, float* C, int ldc);

namespace detail {
constexpr int kMR = 6, kNR = 16;  // micro-tile: 6 rows x 16 columns (12 ymm accumulators)
// acc[kMR][kNR] = sum_k a[k*kMR + i] * b[k*kNR + j] over packed panels.
void gemm_micro_scalar(int K, const float* a, const float* b, float* acc);
void gemm_micro_avx2(int K, const float* a, const float* b, float* acc);  // x86-64 builds
void gemm_micro_neon(int K, const float* a, const float* b, float* acc);  // aarch64 builds
}  // namespace detail

}  // namespace s2f::nn::train
