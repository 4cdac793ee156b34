// Winograd F(2x2, rxr) transforms (Lavin & Gray 2016) for r = 3 and r = 5, on
// the points 0, 1, -1 (r = 3) and 0, 1, -1, 2, -2 (r = 5), each with the point
// at infinity: a 2x2 output tile reads an a x a input patch, a = r + 1, and
// the conv becomes a * a products per tile: 16 instead of 36 multiplies for
// 3x3, 36 instead of 100 for 5x5. Shared by the packing (layout.cpp), the
// scalar reference and the SIMD template (simd/winograd.h).
//   input:  B^T d B     output: A^T m A     weights: G g G^T
#pragma once

namespace s2f::nn {

template <int R>
struct WinoF2;

template <>
struct WinoF2<3> {
  static constexpr int A = 4;
  static constexpr float BT[4][4] = {{1, 0, -1, 0}, {0, 1, 1, 0}, {0, -1, 1, 0}, {0, 1, 0, -1}};
  static constexpr float AT[2][4] = {{1, 1, 1, 0}, {0, 1, -1, -1}};
  static constexpr double G[4][3] = {{1, 0, 0}, {0.5, 0.5, 0.5}, {0.5, -0.5, 0.5}, {0, 0, 1}};
};

template <>
struct WinoF2<5> {
  static constexpr int A = 6;
  static constexpr float BT[6][6] = {{4, 0, -5, 0, 1, 0},  {0, -4, -4, 1, 1, 0}, {0, 4, -4, -1, 1, 0},
                                     {0, -2, -1, 2, 1, 0}, {0, 2, -1, -2, 1, 0}, {0, 4, 0, -5, 0, 1}};
  static constexpr float AT[2][6] = {{1, 1, 1, 1, 1, 0}, {0, 1, -1, 2, -2, 1}};
  static constexpr double G[6][5] = {{1.0 / 4, 0, 0, 0, 0},
                                     {-1.0 / 6, -1.0 / 6, -1.0 / 6, -1.0 / 6, -1.0 / 6},
                                     {-1.0 / 6, 1.0 / 6, -1.0 / 6, 1.0 / 6, -1.0 / 6},
                                     {1.0 / 24, 1.0 / 12, 1.0 / 6, 1.0 / 3, 2.0 / 3},
                                     {1.0 / 24, -1.0 / 12, 1.0 / 6, -1.0 / 3, 2.0 / 3},
                                     {0, 0, 0, 0, 1}};
};

}  // namespace s2f::nn
