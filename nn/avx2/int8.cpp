// AVX2 int8 conv and FC: vpmaddubsw (u8 x s8 pairs to int16; activations are
// 0..127, so it never saturates) then vpmaddwd against ones to int32.
#include <immintrin.h>

#include <cmath>
#include <cstring>

#include "nn/simd/conv_i8_tile.h"

namespace s2f::nn::avx2 {

namespace {

inline __m256i dot(__m256i acc, __m256i a_u8, __m256i w_s8) {
  const __m256i pairs = _mm256_maddubs_epi16(a_u8, w_s8);
  return _mm256_add_epi32(acc, _mm256_madd_epi16(pairs, _mm256_set1_epi16(1)));
}

// 8 output channels x 4 input channels per weight vector.
struct Conv {
  static constexpr int cb = 8;
  using Acc = __m256i;
  using Wv = __m256i;
  static Acc zero() { return _mm256_setzero_si256(); }
  static Wv load_w(const int8_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }
  static __m256i bcast(const int8_t* p) {
    int32_t v;
    std::memcpy(&v, p, 4);
    return _mm256_set1_epi32(v);
  }
  static Acc dot(Acc acc, __m256i a, Wv w) { return avx2::dot(acc, a, w); }
  static void store(float* out, Acc acc, const float* s, const float* b, bool relu) {
    __m256 v = _mm256_fmadd_ps(_mm256_cvtepi32_ps(acc), _mm256_loadu_ps(s), _mm256_loadu_ps(b));
    if (relu) v = _mm256_max_ps(v, _mm256_setzero_ps());
    _mm256_storeu_ps(out, v);
  }
};

inline __m256i load(const int8_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }

inline int32_t hsum(__m256i v) {
  __m128i s = _mm_add_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
  s = _mm_add_epi32(s, _mm_shuffle_epi32(s, 0x4e));
  s = _mm_add_epi32(s, _mm_shuffle_epi32(s, 0xb1));
  return _mm_cvtsi128_si32(s);
}

inline float finish(int32_t acc, float scale, float bias, bool relu) {
  const float v = std::fma(float(acc), scale, bias);
  return relu && v < 0 ? 0.0f : v;
}

}  // namespace

void conv_i8(const ConvDesc& d, const int8_t* in, const int8_t* w, const float* scale, const float* bias,
             float* out, int y0, int y1) {
  simd::conv_i8<Conv, 8>(d, in, w, scale, bias, out, y0, y1);
}

// Four rows per pass share each 32-byte load of x.
void fc_i8(const FcDesc& d, const int8_t* x, const int8_t* w, const float* scale, const float* bias, float* y,
           int o0, int o1) {
  const size_t n = size_t(d.in);
  int o = o0;
  for (; o + 4 <= o1; o += 4) {
    const int8_t* r = w + size_t(o) * n;
    __m256i a0 = _mm256_setzero_si256(), a1 = a0, a2 = a0, a3 = a0;
    for (size_t i = 0; i < n; i += 32) {
      for (int k = 0; k < 4; ++k) _mm_prefetch(reinterpret_cast<const char*>(r + k * n + i + 1024), _MM_HINT_T0);
      const __m256i xv = load(x + i);
      a0 = dot(a0, xv, load(r + i));
      a1 = dot(a1, xv, load(r + n + i));
      a2 = dot(a2, xv, load(r + 2 * n + i));
      a3 = dot(a3, xv, load(r + 3 * n + i));
    }
    const int32_t s[4] = {hsum(a0), hsum(a1), hsum(a2), hsum(a3)};
    for (int k = 0; k < 4; ++k) y[o + k] = finish(s[k], scale[o + k], bias[o + k], d.relu);
  }
  for (; o < o1; ++o) {
    const int8_t* r = w + size_t(o) * n;
    __m256i a = _mm256_setzero_si256();
    for (size_t i = 0; i < n; i += 32) a = dot(a, load(x + i), load(r + i));
    y[o] = finish(hsum(a), scale[o], bias[o], d.relu);
  }
}

}  // namespace s2f::nn::avx2
