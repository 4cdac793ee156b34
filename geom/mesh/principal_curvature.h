// Per-vertex principal curvatures and directions by Rusinkiewicz (2004),
// "Estimating curvatures and their derivatives on triangle meshes": a second
// fundamental form per triangle fitted to the differences of vertex normals
// along its edges, rotated into each vertex's tangent frame and averaged
// with corner-area weights. Convex is positive for outward normals.
#pragma once
#include <Eigen/Core>

namespace s2f::geom {

// Template-topology set-up, shared by every mesh with these faces.
struct PrincipalCurvatureData {
  Eigen::MatrixXi F;      // #F by 3 triangles
  Eigen::VectorXi faces;  // the triangles that contribute (all when built without a subset)
  int n_vertices = 0;
};
// `faces` (indices into F) restricts the estimate to those triangles: only
// their vertices get curvatures, exact where all their triangles are in the set.
void principal_curvature_precompute(const Eigen::MatrixXi& F, int n_vertices,
                                    PrincipalCurvatureData& data);
void principal_curvature_precompute(const Eigen::MatrixXi& F, int n_vertices,
                                    const Eigen::VectorXi& faces, PrincipalCurvatureData& data);

// V: #V by 3 positions, N: #V by 3 unit vertex normals (per_vertex_normals).
// Outputs PD1, PD2: #V by 3 unit principal directions (tangent to N);
// PV1 >= PV2: #V principal curvatures (1 / length unit). Vertices in no
// triangle get zeros.
void principal_curvature(const PrincipalCurvatureData& data, const Eigen::MatrixXd& V,
                         const Eigen::MatrixXd& N, Eigen::MatrixXd& PD1, Eigen::MatrixXd& PD2,
                         Eigen::VectorXd& PV1, Eigen::VectorXd& PV2);

// Convenience: precompute, normals and curvature in one call.
void principal_curvature(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::MatrixXd& PD1,
                         Eigen::MatrixXd& PD2, Eigen::VectorXd& PV1, Eigen::VectorXd& PV2);

}  // namespace s2f::geom
