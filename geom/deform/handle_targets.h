// Handle target positions for the sketch-driven edits (paper 5.1, 5.2): the
// follow-up sketch sets screen x, y and keeps depth; a line gesture
// translates the handles in the view plane.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace s2f::geom {

// targets (#H by 3): handle k at screen point xy.row(k) (#H by 2, model
// centimetres in `view`, see ortho_view.h) keeping its current depth in V
// (#V by 3). Front view: target x, y from the sketch, z unchanged.
bool follow_up_targets(const Eigen::MatrixXd& V, const std::vector<int>& handles,
                       const Eigen::MatrixXd& xy, const Eigen::Matrix3d& view,
                       Eigen::MatrixXd& targets, std::string& error);

// targets (#H by 3): the handles moved by the screen vector dxy (cm) in `view`.
bool translate_targets(const Eigen::MatrixXd& V, const std::vector<int>& handles,
                       const Eigen::Vector2d& dxy, const Eigen::Matrix3d& view,
                       Eigen::MatrixXd& targets, std::string& error);

// Checks handle ids against #V: false + error naming the first bad one.
bool handles_valid(const std::vector<int>& handles, int n_vertices, std::string& error);

}  // namespace s2f::geom
