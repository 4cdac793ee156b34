// Max pooling and ReLU on channel-blocked activations, generic over V (see vec.h).
#pragma once
#include "nn/ops.h"

namespace s2f::nn::simd {

// in [ceil(c/W)][ih][iw][W] -> out [ceil(c/W)][oh][ow][W], rows [y0, y1).
template <class V>
void maxpool_blocked(const PoolDesc& d, const float* in, float* out, int y0, int y1) {
  constexpr int W = V::W;
  const int nb = (d.c + W - 1) / W;
  for (int b = 0; b < nb; ++b) {
    const float* ib = in + size_t(b) * d.ih * d.iw * W;
    float* ob = out + size_t(b) * d.oh * d.ow * W;
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < d.ow; ++x) {
        const float* p = ib + (size_t(y * d.stride) * d.iw + x * d.stride) * W;
        typename V::T m = V::load(p);
        for (int ky = 0; ky < d.k; ++ky)
          for (int kx = 0; kx < d.k; ++kx) m = V::max(m, V::load(p + (ky * d.iw + kx) * W));
        V::store(ob + (size_t(y) * d.ow + x) * W, m);
      }
  }
}

template <class V>
void relu_vec(float* x, size_t n) {
  constexpr int W = V::W;
  size_t i = 0;
  for (; i + W <= n; i += W) V::store(x + i, V::max(V::load(x + i), V::zero()));
  for (; i < n; ++i) x[i] = x[i] < 0 ? 0.0f : x[i];  // tail
}

}  // namespace s2f::nn::simd
