// Suggestive contours (DeCarlo, Finkelstein, Rusinkiewicz, Santella 2003):
// on the front-facing surface, the zeros of the radial curvature kappa_r
// (normal curvature in the direction w of the view vector projected onto
// the tangent plane) where its derivative along w is positive; drawn where
// the surface would have a contour in a nearby view: folds, creases, dimples.
// Curvature from principal_curvature (Rusinkiewicz 2004).
#pragma once
#include <Eigen/Core>

namespace s2f::geom {

struct SuggestiveContourParams {
  Eigen::Vector3d view = Eigen::Vector3d::UnitZ();  // towards the viewer (orthographic)
  // Keep a zero crossing when D_w kappa_r / |w| (1 / cm^2 for cm meshes) is at least this.
  double min_strength = 0.0;
  // ... and the surface is turned at least this far from the view (|w| >=
  // sin(min_angle)): near-frontal patches have an ill-defined w (DeCarlo's theta_c).
  double min_angle_radians = 0.3;
};

// One segment per triangle crossed by a suggestive contour.
struct ContourSegments {
  Eigen::MatrixXd A, B;  // #S by 3 endpoints (on triangle edges)
  Eigen::MatrixXi edge_a,
      edge_b;                // #S by 2: vertex pairs (smaller id first) of the edges A and B lie on
  Eigen::VectorXd strength;  // #S: D_w kappa_r / |w| of the triangle
  Eigen::VectorXi face;      // #S: the triangle
  long size() const { return long(face.size()); }
};

// Radial curvature per vertex (#V) for view direction `view` from the
// principal curvatures (PD1, PD2: #V by 3; PV1, PV2: #V) and normals N (#V by 3).
Eigen::VectorXd radial_curvature(const Eigen::MatrixXd& N, const Eigen::MatrixXd& PD1,
                                 const Eigen::MatrixXd& PD2, const Eigen::VectorXd& PV1,
                                 const Eigen::VectorXd& PV2, const Eigen::Vector3d& view);

// Suggestive contour segments over the triangles `faces` (indices into F,
// #F by 3) of V (#V by 3) with vertex normals N and radial curvature kr
// (#V, from radial_curvature with the same view).
void suggestive_contours(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                         const Eigen::MatrixXd& N, const Eigen::VectorXd& kr,
                         const Eigen::VectorXi& faces, const SuggestiveContourParams& params,
                         ContourSegments& out);

}  // namespace s2f::geom
