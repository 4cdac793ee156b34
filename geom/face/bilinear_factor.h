// The bilinear core factored for fast reconstruction: C ~ B K, B the n by r
// leading left singular directions of C (as a matrix, n by r_id * r_ex) and
// K their coefficients. A face is then B (K (v kron u)): one pass over
// n * r floats instead of the n * r_id * r_ex of the core (17 MB instead of
// 108 MB at r = 128), which is what makes a stroke's face fit in a frame.
// The truncation error is measured and reported (bilinear_factor_error).
#pragma once
#include <Eigen/Core>
#include <string>

#include "geom/face/bilinear_model.h"

namespace s2f::geom {

struct BilinearFactor {
  Eigen::MatrixXf basis;   // n by r
  Eigen::MatrixXf coeffs;  // r by r_id * r_ex (layout as BilinearModel::core's columns)
  int r_id = 0;            // u's length (coeffs' columns are r_id * r_ex)
  long n() const { return long(basis.rows()); }
  int rank() const { return int(basis.cols()); }
};

// Truncated SVD of `core` (n by r_id * r_ex) through its Gram matrix in
// double, computed in fixed row blocks summed in order (the same factor for
// any thread count). rank: 1..r_id * r_ex.
void bilinear_factor(const Eigen::MatrixXf& core, int r_id, int rank, BilinearFactor& f, int threads = 2);

// K (v kron u): the r coefficients of the face (u, v).
Eigen::VectorXf bilinear_factor_code(const BilinearFactor& f, const Eigen::VectorXf& u, const Eigen::VectorXf& v);
// B z on `threads` threads (row ranges; each row's sum is the same whatever the count).
Eigen::VectorXf bilinear_factor_eval(const BilinearFactor& f, const Eigen::VectorXf& z, int threads = 1);

// Per-vertex distance (xyz interleaved, in the core's units) between the exact
// C x2 u x3 v and the factored face, over the database codes
// (mode_id row i, mode_ex row e) of `samples` pairs spread over the grid.
void bilinear_factor_error(const BilinearModel& model, const BilinearFactor& f, int samples, double& mean,
                           double& max);

// One binary file: header (magic, version, n, rank, r_id, k), basis, coeffs,
// checksum (base/hash.h file_checksum). Written atomically.
bool write_bilinear_factor(const std::string& path, const BilinearFactor& f, std::string& error);
bool read_bilinear_factor(const std::string& path, BilinearFactor& f, std::string& error);

}  // namespace s2f::geom
