// A compressed-column matrix as plain arrays (Eigen::SparseMatrix's own), for
// arap_rows_avx2.cpp, which includes no Eigen.
#pragma once

namespace s2f::geom {

struct ArapCsc {
  const int* outer;   // #cols + 1 column starts
  const int* inner;   // row indices
  const double* val;  // values
  const int* nnz;     // per-column counts when not compressed, else null
  int end(int c) const { return nnz ? outer[c] + nnz[c] : outer[c + 1]; }
};

}  // namespace s2f::geom
