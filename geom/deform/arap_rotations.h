// Local step of as-rigid-as-possible deformation (Sorkine & Alexa 2007): the
// rotation of each vertex's one-ring from rest to deformed positions.
#pragma once
#include <Eigen/Core>
#include <Eigen/Sparse>
#include <vector>

namespace s2f::geom {

// For each vertex i in `vertices`, R[i] = the rotation maximising
// tr(R S_i) with S_i = sum_j |w_ij| (p_j - p_i)(x_j - x_i)^T over the
// neighbours j of i in L (#V by #V, weights w_ij off the diagonal), P the rest
// and X the deformed positions (#V by 3 each). R must hold #V matrices;
// entries of other vertices are left as they are.
void arap_rotations(const Eigen::SparseMatrix<double>& L, const Eigen::MatrixXd& P,
                    const Eigen::MatrixXd& X, const std::vector<int>& vertices,
                    std::vector<Eigen::Matrix3d>& R);

// The same on row-major #V by 3 arrays P3, X3 (x y z per vertex) for the
// `count` vertices at `vertices`, the path laplacian_deform_solve takes (one
// slice per thread): kArapPolarLanes covariances at a time gathered into
// lanes, their polar factors by arap_polar_lanes, closest_rotation_fast for
// the lanes it flags. R9 (9 doubles per vertex of the mesh) gets vertex i's
// rotation column-major (as Eigen::Matrix3d) at R9 + 9 i; other vertices'
// entries are left as they are.
void arap_rotations(const Eigen::SparseMatrix<double>& L, const double* P3, const double* X3,
                    const int* vertices, int count, double* R9);

// Rotations of kArapPolarLanes matrices M at once (entry-major lanes, as in
// arap_polar.h): arap_polar_lanes, then closest_rotation_fast for the lanes
// it flags (rank < 3, reflections, zero). R gets every lane's rotation, same
// layout.
void closest_rotation_lanes(const double* M, double* R);

// ARAP energy of X against rest P (#V by 3 each): sum over vertices i of
// min over rotations R_i of sum_j |w_ij| |(x_j - x_i) - R_i (p_j - p_i)|^2,
// the rotations fitted by arap_rotations.
double arap_energy(const Eigen::SparseMatrix<double>& L, const Eigen::MatrixXd& P,
                   const Eigen::MatrixXd& X);

// The previous local step, kept for comparison (bench, tests): one vertex at
// a time through closest_rotation_fast, into R (#V matrices).
void arap_rotations_per_vertex(const Eigen::SparseMatrix<double>& L, const double* P3,
                               const double* X3, const int* vertices, int count,
                               std::vector<Eigen::Matrix3d>& R);

// The rotation nearest to a 3 by 3 matrix M (polar factor, det +1): the R that
// maximises tr(R^T M). Used by arap_rotations with M = S_i^T.
Eigen::Matrix3d closest_rotation(const Eigen::Matrix3d& M);

// The same from the closed-form 3 by 3 eigen-decomposition of M^T M (a few
// hundred flops instead of a Jacobi SVD); agrees with closest_rotation to
// ~1e-9 for the covariances ARAP meets, falls back to it for rank < 2.
Eigen::Matrix3d closest_rotation_fast(const Eigen::Matrix3d& M);

}  // namespace s2f::geom
