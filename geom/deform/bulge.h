// Bulge and depress (paper 3.3: the up/down roll gestures, 3 strengths each):
// handle targets pushed along the surface normal.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace s2f::geom {

// Distance per level in centimetres (level 3 = 3 x this); the face is ~20 cm tall.
constexpr double kBulgeStepCm = 0.15;

// targets (#H by 3): handle k moved by level * step along its area-weighted
// vertex normal in V (#V by 3), F (#F by 3). level in {-3..-1, 1..3}:
// positive bulges outwards, negative depresses. Refuses other levels, a
// non-positive or NaN step, bad handles, and handles with no normal.
bool bulge_targets(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                   const std::vector<int>& handles, int level, double step,
                   Eigen::MatrixXd& targets, std::string& error);

}  // namespace s2f::geom
