// AVX-512 int8 conv and FC, shared by int8.cpp (AVX-512BW: vpmaddubsw +
// vpmaddwd) and int8_vnni.cpp (vpdpbusd); included by those two files only.
// Both give the exact int32 sums: activations are 0..127 (ops_int8.h).
#pragma once
#include <immintrin.h>

#include <cmath>
#include <cstring>

#include "nn/simd/conv_i8_tile.h"

namespace s2f::nn::avx512_i8 {

template <bool Vnni>
inline __m512i dot(__m512i acc, __m512i a_u8, __m512i w_s8) {
  if constexpr (Vnni) {
    return _mm512_dpbusd_epi32(acc, a_u8, w_s8);
  } else {
    const __m512i pairs = _mm512_maddubs_epi16(a_u8, w_s8);  // no saturation: a <= 127
    return _mm512_add_epi32(acc, _mm512_madd_epi16(pairs, _mm512_set1_epi16(1)));
  }
}

// 16 output channels x 4 input channels per weight vector.
template <bool Vnni>
struct Conv {
  static constexpr int cb = 16;
  using Acc = __m512i;
  using Wv = __m512i;
  static Acc zero() { return _mm512_setzero_si512(); }
  static Wv load_w(const int8_t* p) { return _mm512_loadu_si512(p); }
  static __m512i bcast(const int8_t* p) {
    int32_t v;
    std::memcpy(&v, p, 4);
    return _mm512_set1_epi32(v);
  }
  static Acc dot(Acc acc, __m512i a, Wv w) { return avx512_i8::dot<Vnni>(acc, a, w); }
  static void store(float* out, Acc acc, const float* s, const float* b, bool relu) {
    // (maskz: gcc 12 warns falsely inside the plain _mm512_cvtepi32_ps.)
    __m512 v = _mm512_fmadd_ps(_mm512_maskz_cvtepi32_ps(0xffff, acc), _mm512_loadu_ps(s), _mm512_loadu_ps(b));
    if (relu) v = _mm512_max_ps(v, _mm512_setzero_ps());
    _mm512_storeu_ps(out, v);
  }
};

// (Not _mm512_reduce_add_epi32: gcc 12 warns inside it.)
inline int32_t hsum(__m512i v) {
  __m256i h = _mm256_add_epi32(_mm512_castsi512_si256(v), _mm512_extracti64x4_epi64(v, 1));
  __m128i s = _mm_add_epi32(_mm256_castsi256_si128(h), _mm256_extracti128_si256(h, 1));
  s = _mm_add_epi32(s, _mm_shuffle_epi32(s, 0x4e));
  s = _mm_add_epi32(s, _mm_shuffle_epi32(s, 0xb1));
  return _mm_cvtsi128_si32(s);
}

inline float finish(int32_t acc, float scale, float bias, bool relu) {
  const float v = std::fma(float(acc), scale, bias);
  return relu && v < 0 ? 0.0f : v;
}

// Four rows per pass share each 64-byte load of x; rows prefetched 1 KB ahead.
template <bool Vnni>
void fc(const FcDesc& d, const int8_t* x, const int8_t* w, const float* scale, const float* bias, float* y,
        int o0, int o1) {
  const size_t n = size_t(d.in);
  int o = o0;
  for (; o + 4 <= o1; o += 4) {
    const int8_t* r = w + size_t(o) * n;
    __m512i a0 = _mm512_setzero_si512(), a1 = a0, a2 = a0, a3 = a0;
    for (size_t i = 0; i < n; i += 64) {
      for (int k = 0; k < 4; ++k) _mm_prefetch(reinterpret_cast<const char*>(r + k * n + i + 1024), _MM_HINT_T0);
      const __m512i xv = _mm512_loadu_si512(x + i);
      a0 = dot<Vnni>(a0, xv, _mm512_loadu_si512(r + i));
      a1 = dot<Vnni>(a1, xv, _mm512_loadu_si512(r + n + i));
      a2 = dot<Vnni>(a2, xv, _mm512_loadu_si512(r + 2 * n + i));
      a3 = dot<Vnni>(a3, xv, _mm512_loadu_si512(r + 3 * n + i));
    }
    const int32_t s[4] = {hsum(a0), hsum(a1), hsum(a2),
                          hsum(a3)};
    for (int k = 0; k < 4; ++k) y[o + k] = finish(s[k], scale[o + k], bias[o + k], d.relu);
  }
  for (; o < o1; ++o) {
    const int8_t* r = w + size_t(o) * n;
    __m512i a = _mm512_setzero_si512();
    for (size_t i = 0; i < n; i += 64) a = dot<Vnni>(a, _mm512_loadu_si512(x + i), _mm512_loadu_si512(r + i));
    y[o] = finish(hsum(a), scale[o], bias[o], d.relu);
  }
}

}  // namespace s2f::nn::avx512_i8
