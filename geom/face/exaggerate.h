// Shape exaggeration (Sela et al. 2015, as in the paper 4.1): scale each
// triangle's surface gradient by a factor that grows with |Gaussian curvature|,
// then rebuild the surface by a Poisson solve with the eyes and mouth held.
// One Laplacian (of the reference mesh) is factorised once for all meshes.
#pragma once
#include <Eigen/Core>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <string>
#include <vector>

namespace s2f::geom {

struct ExaggerateData {
  Eigen::MatrixXi F;                     // #F by 3 triangles
  Eigen::SparseMatrix<double> G;         // 3#F by #V gradient on the reference
  Eigen::SparseMatrix<double> GtA;       // #V by 3#F: G^T diag(area)
  Eigen::SparseMatrix<double> L_fc;      // #free by #fixed block of G^T A G
  std::vector<int> fixed;                // held vertices
  std::vector<int> free_vertices;        // the others, in order
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;  // on the #free block
  Eigen::Matrix<bool, Eigen::Dynamic, 1> boundary;  // #V boundary flags of F
  Eigen::VectorXd taper;                 // #V in [0, 1]: 0 at the fixed vertices, 1 far away
  double gamma = 1.0;                    // curvature exponent
  double taper_cm = 2.5;                 // distance over which the scaling fades in
  int smoothing = 20;                    // averaging rounds on the per-vertex weight
};

// Factorises the Poisson system of reference V_ref (#V by 3) with vertices
// `fixed` held. False with `error` when the fixed set is empty or invalid.
bool exaggerate_precompute(const Eigen::MatrixXd& V_ref, const Eigen::MatrixXi& F,
                           const std::vector<int>& fixed, ExaggerateData& data,
                           std::string& error);

// Exaggerates V (#V by 3, same topology) by `factor` (1: unchanged, up to the
// solver's precision) into V_out. Fixed vertices keep their positions.
void exaggerate(const ExaggerateData& data, const Eigen::MatrixXd& V, double factor,
                Eigen::MatrixXd& V_out);

// Per-triangle gradient scale (#F) that `exaggerate` uses for V and `factor`.
Eigen::VectorXd exaggeration_scales(const ExaggerateData& data, const Eigen::MatrixXd& V,
                                    double factor);

// The eye and mouth region of the ICT template: template vertices within
// `radius` cm of the eye (36-47) and mouth (48-67) landmarks of V (#V by 3).
std::vector<int> eye_mouth_region(const Eigen::MatrixXd& V, const std::vector<int>& landmarks68,
                                  double eye_radius, double mouth_radius);

}  // namespace s2f::geom
