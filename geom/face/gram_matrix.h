// G = A'A for a column-major float matrix A (rows x k), the normal matrix of
// a least-squares fit (linear_fit_lines). Each entry is summed in one fixed
// order: 16 lanes, lane l taking rows l, l + 16, ... (rows past the end read
// as zero), then the lanes pairwise (l + 8, then + 4, + 2, + 1); every product
// and sum rounded on its own (no fused multiply-add, no contraction). So the
// scalar reference and every SIMD kernel give the same bits, and a session
// replays to its checksum whatever the CPU's level.
#pragma once
#include <Eigen/Core>

#include "base/cpu_features.h"

namespace s2f::geom {

constexpr int kGramLanes = 16;

// The lower triangle (i >= j) of A'A into G (k x k, column-major, leading
// dimension k); A column-major with leading dimension lda >= rows. The upper
// triangle is left as it was.
using GramKernel = void (*)(const float* A, long lda, long rows, int k, float* G);
// The kernel of each SIMD level (gram_matrix_*.cpp; the scalar one is the
// reference), or null where this build or CPU lacks it.
GramKernel gram_matrix_kernel(SimdLevel level);
// The level gram_matrix uses: simd_level() where it has a kernel, else scalar.
SimdLevel gram_matrix_level();
// A'A, both triangles.
Eigen::MatrixXf gram_matrix(const Eigen::Ref<const Eigen::MatrixXf>& A);

}  // namespace s2f::geom
