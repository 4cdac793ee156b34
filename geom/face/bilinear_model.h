// Bilinear (Tucker-2) face model, as FaceWarehouse and the paper (4.2):
//   V = C x2 u x3 v,   C: n coordinates by r_id by r_ex.
// Built by N-mode SVD of a tensor T (n by I identities by E expressions),
// truncated in the identity and expression modes only.
#pragma once
#include <Eigen/Core>
#include <string>

namespace s2f::geom {

struct BilinearModel {
  Eigen::MatrixXd mode_id;  // I by r_id: identity-mode singular vectors (rows: tensor identities)
  Eigen::MatrixXd mode_ex;  // E by r_ex: expression-mode singular vectors
  Eigen::MatrixXf core;     // n by (r_id * r_ex); column a + r_id * b holds C(:, a, b)

  int r_id() const { return int(mode_id.cols()); }
  int r_ex() const { return int(mode_ex.cols()); }
  long n() const { return long(core.rows()); }
};

// A tensor T stored as `data[(i * E + e) * n + k]`: I identities, E expressions,
// n coordinates each (one mesh's xyz, interleaved, per (i, e)).
struct TensorView {
  const float* data = nullptr;
  long n = 0;
  int I = 0, E = 0;
  const float* slice(int i, int e) const { return data + (long(i) * E + e) * n; }
};

// Leading r_id identity-mode and r_ex expression-mode singular vectors of T
// (eigenvectors of the mode Gram matrices, in double, descending; each column's
// sign fixed so its largest-magnitude entry is positive). Uses `threads` threads.
void hosvd_modes(const TensorView& T, int r_id, int r_ex, Eigen::MatrixXd& mode_id,
                 Eigen::MatrixXd& mode_ex, int threads = 2);

// Core C = T x2 mode_id^T x3 mode_ex^T (n by r_id*r_ex, layout as BilinearModel::core).
Eigen::MatrixXf bilinear_core(const TensorView& T, const Eigen::MatrixXd& mode_id,
                              const Eigen::MatrixXd& mode_ex, int threads = 2);

// V = C x2 u x3 v: n coordinates (u: r_id, v: r_ex).
Eigen::VectorXf bilinear_eval(const BilinearModel& model, const Eigen::VectorXf& u,
                              const Eigen::VectorXf& v);

// Least-squares u, v with C x2 u x3 v ~ target over the coordinates `rows`
// (all when empty), by alternating solves from (u, v), `iterations` rounds,
// ridge `lambda` towards zero. u, v are updated in place.
void bilinear_fit(const BilinearModel& model, const Eigen::VectorXf& target,
                  const Eigen::VectorXi& rows, int iterations, double lambda, Eigen::VectorXf& u,
                  Eigen::VectorXf& v);

// bilinear_fit through a Gram matrix: u, v minimising z'Gz - 2z'h (z = u (x) v,
// index a + r_id b) from the given u, v by alternating solves (with v fixed the
// loss is quadratic in u with matrix J'GJ, J = v (x) I; likewise for v; a ridge
// of 1e-9 of the mean diagonal keeps them defined). With G = C'WC, h = C'Wt it
// fits target t under vertex weights W, and a face costs one C'Wt, not the
// 33,744 x 800 core in every round.
void bilinear_fit_gram(const Eigen::MatrixXf& G, const Eigen::VectorXf& h, int iterations, Eigen::VectorXf& u,
                       Eigen::VectorXf& v);

// The committed mode matrices: text file, exact (%.17g) so the core can be rebuilt
// identically from the ICT data on any machine.
bool write_modes(const std::string& path, const Eigen::MatrixXd& mode_id,
                 const Eigen::MatrixXd& mode_ex, const std::string& comment, std::string& error);
bool read_modes(const std::string& path, Eigen::MatrixXd& mode_id, Eigen::MatrixXd& mode_ex,
                std::string& error);

// The whole model in one binary file (model folder): header, modes, core.
bool write_bilinear(const std::string& path, const BilinearModel& model, std::string& error);
bool read_bilinear(const std::string& path, BilinearModel& model, std::string& error);

}  // namespace s2f::geom
