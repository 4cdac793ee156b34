// A linear face (linear_face_model.h) fitted to lines drawn in the front
// view: each constraint asks one vertex's projection to lie on a line,
// n . (x, y) = offset, with a weight. Only the normal part is constrained,
// so a point may slide along its line: a drawn curve says where the face's
// curve is, not which vertex lies at which point of it (Besl and McKay's
// point-to-plane ICP, in 2D). The weights are the maximum a posteriori under
// a Gaussian prior on the weights.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "geom/face/linear_face_model.h"

namespace s2f::geom {

struct LineConstraint {
  int vertex = -1;                          // template vertex
  Eigen::Vector2d normal{0, 1};             // unit, model x-y plane
  double offset = 0;                        // n . (x, y) it should have (cm)
  double weight = 1;                        // per cm^2
};

// w minimising sum_c weight_c (n_c . xy_c(w) - offset_c)^2 + sum_j ((w_j - prior_mean_j) / prior_sd_j)^2
// (prior_mean, prior_sd: k each, prior_sd positive).
// Constraints naming a vertex outside the model are skipped; no constraint
// gives prior_mean.
Eigen::VectorXd linear_fit_lines(const LinearFaceModel& m, const std::vector<LineConstraint>& constraints,
                                 const Eigen::VectorXd& prior_mean, const Eigen::VectorXd& prior_sd);

}  // namespace s2f::geom
