#include "nn/train/gemm.h"

#include "base/cpu_features.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace s2f::nn::train {

namespace detail {

void gemm_micro_scalar(int K, const float* a, const float* b, float* acc) {
  float c[kMR][kNR] = {};
  for (int k = 0; k < K; ++k, a += kMR, b += kNR)
    for (int i = 0; i < kMR; ++i)
      for (int j = 0; j < kNR; ++j) c[i][j] += a[i] * b[j];
  std::memcpy(acc, c, sizeof c);
}

}  // namespace detail

namespace {

using namespace detail;
using MicroFn = void (*)(int, const float*, const float*, float*);

// Block sizes: an A block (MC x KC, 96 KiB) stays in L2, a B panel strip
// (KC x NR, 16 KiB) in L1.
constexpr int kMC = 96, kKC = 256, kNC = 2048;

// Packs op(A)[i0 .. i0+mc)[k0 .. k0+kc) into kMR-row strips, k-major, zero padded.
void pack_a(bool ta, const float* A, int lda, int i0, int mc, int k0, int kc, float* out) {
  for (int is = 0; is < mc; is += kMR) {
    const int mr = std::min(kMR, mc - is);
    for (int k = 0; k < kc; ++k, out += kMR) {
      int i = 0;
      if (!ta)
        for (; i < mr; ++i) out[i] = A[size_t(i0 + is + i) * lda + (k0 + k)];
      else
        for (; i < mr; ++i) out[i] = A[size_t(k0 + k) * lda + (i0 + is + i)];
      for (; i < kMR; ++i) out[i] = 0;
    }
  }
}

// Packs op(B)[k0 .. k0+kc)[j0 .. j0+nc) into kNR-column strips, k-major, zero padded.
void pack_b(bool tb, const float* B, int ldb, int k0, int kc, int j0, int nc, float* out) {
  for (int js = 0; js < nc; js += kNR) {
    const int nr = std::min(kNR, nc - js);
    for (int k = 0; k < kc; ++k, out += kNR) {
      int j = 0;
      if (!tb) {
        const float* row = B + size_t(k0 + k) * ldb + j0 + js;
        for (; j < nr; ++j) out[j] = row[j];
      } else {
        for (; j < nr; ++j) out[j] = B[size_t(j0 + js + j) * ldb + (k0 + k)];
      }
      for (; j < kNR; ++j) out[j] = 0;
    }
  }
}

GemmIsa detect() {
  if (simd_level() == SimdLevel::scalar) return GemmIsa::scalar;  // S2F_ISA=scalar
  if (gemm_isa_available(GemmIsa::avx2)) return GemmIsa::avx2;
  return gemm_isa_available(GemmIsa::neon) ? GemmIsa::neon : GemmIsa::scalar;
}

}  // namespace

// A micro-kernel is available when this build holds it (its architecture's
// file, nn/train/CMakeLists.txt) and the CPU runs it.
bool gemm_isa_available(GemmIsa i) {
  switch (i) {
    case GemmIsa::scalar: return true;
#if defined(__x86_64__)
    case GemmIsa::avx2: return cpu_supports(SimdLevel::avx2);
#endif
#if defined(__aarch64__)
    case GemmIsa::neon: return cpu_supports(SimdLevel::neon);
#endif
    default: return false;
  }
}

GemmIsa gemm_isa_best() {
  static const GemmIsa best = detect();
  return best;
}

const char* gemm_isa_name(GemmIsa i) {
  return i == GemmIsa::avx2 ? "avx2" : i == GemmIsa::neon ? "neon" : "scalar";
}

void sgemm_isa(GemmIsa isa, bool ta, bool tb, int M, int N, int K, float alpha, const float* A,
               int lda, const float* B, int ldb, float beta, float* C, int ldc) {
  if (M <= 0 || N <= 0) return;
  for (int i = 0; i < M; ++i) {
    float* c = C + size_t(i) * ldc;
    if (beta == 0) std::fill(c, c + N, 0.0f);
    else if (beta != 1)
      for (int j = 0; j < N; ++j) c[j] *= beta;
  }
  if (K <= 0 || alpha == 0) return;
  MicroFn micro = gemm_micro_scalar;
#if defined(__x86_64__)
  if (isa == GemmIsa::avx2) micro = gemm_micro_avx2;
#endif
#if defined(__aarch64__)
  if (isa == GemmIsa::neon) micro = gemm_micro_neon;
#endif
  // Per-thread packing buffers, grown once.
  thread_local std::vector<float> pa, pb;
  const int nc_max = std::min(kNC, (N + kNR - 1) / kNR * kNR);
  pa.resize(size_t(kMC) * kKC);
  pb.resize(size_t(kKC) * nc_max);
  alignas(32) float acc[kMR * kNR];
  for (int j0 = 0; j0 < N; j0 += kNC) {
    const int nc = std::min(kNC, N - j0);
    for (int k0 = 0; k0 < K; k0 += kKC) {
      const int kc = std::min(kKC, K - k0);
      pack_b(tb, B, ldb, k0, kc, j0, nc, pb.data());
      for (int i0 = 0; i0 < M; i0 += kMC) {
        const int mc = std::min(kMC, M - i0);
        pack_a(ta, A, lda, i0, mc, k0, kc, pa.data());
        for (int js = 0; js < nc; js += kNR) {
          const int nr = std::min(kNR, nc - js);
          const float* bp = pb.data() + size_t(js) * kc;
          for (int is = 0; is < mc; is += kMR) {
            const int mr = std::min(kMR, mc - is);
            micro(kc, pa.data() + size_t(is) * kc, bp, acc);
            for (int i = 0; i < mr; ++i) {
              float* c = C + size_t(i0 + is + i) * ldc + j0 + js;
              const float* a = acc + i * kNR;
              for (int j = 0; j < nr; ++j) c[j] += alpha * a[j];
            }
          }
        }
      }
    }
  }
}

void sgemm(bool ta, bool tb, int M, int N, int K, float alpha, const float* A, int lda,
           const float* B, int ldb, float beta, float* C, int ldc) {
  sgemm_isa(gemm_isa_best(), ta, tb, M, N, K, alpha, A, lda, B, ldb, beta, C, ldc);
}

}  // namespace s2f::nn::train
