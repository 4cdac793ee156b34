#include "engine/gesture_ops.h"

#include <algorithm>

#include "geom/deform/bulge.h"
#include "geom/deform/region.h"
#include "geom/deform/silhouette_edit.h"

namespace s2f::engine {

const char* gesture_op_name(GestureOp op) {
  switch (op) {
    case GestureOp::move_handles: return "move_handles";
    case GestureOp::silhouette_edit: return "silhouette_edit";
    case GestureOp::set_region: return "set_region";
    case GestureOp::undo: return "undo";
    case GestureOp::redo: return "redo";
    case GestureOp::bulge: return "bulge";
    case GestureOp::depress: return "depress";
  }
  return "unknown";
}

GestureAction gesture_action(Gesture g, bool handles_marked) {
  switch (g) {
    case Gesture::line: return {handles_marked ? GestureOp::move_handles : GestureOp::silhouette_edit, 0};
    case Gesture::region: return {GestureOp::set_region, 0};
    case Gesture::left_arrow: return {GestureOp::undo, 0};
    case Gesture::right_arrow: return {GestureOp::redo, 0};
    case Gesture::up_roll_1: return {GestureOp::bulge, 1};
    case Gesture::up_roll_2: return {GestureOp::bulge, 2};
    case Gesture::up_roll_3: return {GestureOp::bulge, 3};
    case Gesture::down_roll_1: return {GestureOp::depress, 1};
    case Gesture::down_roll_2: return {GestureOp::depress, 2};
    case Gesture::down_roll_3: return {GestureOp::depress, 3};
  }
  return {GestureOp::undo, 0};
}

namespace {

// The region an edit of `handles` works in: the lasso's with the handles
// added (they always move), or with no lasso the vertices within
// auto_region_cm of the handles (kept while the handles stay).
bool edit_region(RefineState& s, const std::vector<int>& handles, std::vector<int>& region, std::string& error) {
  if (!s.region.empty()) {
    region = s.region;
    region.insert(region.end(), handles.begin(), handles.end());
    std::sort(region.begin(), region.end());
    region.erase(std::unique(region.begin(), region.end()), region.end());
    return true;
  }
  if (s.auto_handles != handles || s.auto_region.empty()) {
    std::vector<int> r;
    if (!geom::region_around(s.V_ref, s.F, handles, s.auto_region_cm, r, error)) return false;
    s.auto_region = std::move(r), s.auto_handles = handles;
  }
  region = s.auto_region;
  return true;
}

// Deforms s.V so `handles` reach `targets` inside their edit_region, and
// records the edit.
bool deform(RefineState& s, const std::vector<int>& handles, const Eigen::MatrixXd& targets,
            const std::string& label, std::string& error) {
  std::vector<int> region;
  if (!edit_region(s, handles, region, error)) return false;
  if (!s.deform_valid || s.deform_handles != handles || s.deform_region != region) {
    geom::LaplacianDeformData d;
    if (!geom::laplacian_deform_precompute(s.V_ref, s.F, handles, region, d, error)) return false;
    s.deform = std::move(d);
    s.deform_handles = handles, s.deform_region = region, s.deform_valid = true;
  }
  Eigen::MatrixXd U;
  if (!geom::laplacian_deform_solve(s.deform, s.V, targets, s.rotation_iterations, U, error)) return false;
  if (!edit_history_record(s.history, s.V, U, label, error)) return false;
  s.V = std::move(U);
  return true;
}

}  // namespace

bool gesture_apply(Gesture g, const Eigen::MatrixXd& stroke, RefineState& s, std::string& error) {
  if (s.V.rows() == 0 || s.V.cols() != 3 || s.F.cols() != 3 || s.V_ref.rows() != s.V.rows()) {
    error = "gesture_apply: no mesh to refine";
    return false;
  }
  if (stroke.cols() != 2 || !stroke.allFinite()) {
    error = "gesture_apply: the stroke must be #P by 2 finite points";
    return false;
  }
  const GestureAction a = gesture_action(g, !s.handles.empty());
  const std::string label = std::string(gesture_op_name(a.op)) + (a.strength ? " " + std::to_string(a.strength) : "");
  switch (a.op) {
    case GestureOp::undo: return edit_history_undo(s.history, s.V, error);
    case GestureOp::redo: return edit_history_redo(s.history, s.V, error);
    case GestureOp::set_region: {
      std::vector<int> r;
      if (!geom::region_lasso(s.V, s.F, s.view, stroke, r, error)) return false;
      s.region = std::move(r);
      return true;
    }
    case GestureOp::move_handles: {
      if (stroke.rows() < 2) {
        error = "gesture_apply: a line needs two points";
        return false;
      }
      const Eigen::Vector2d d = (stroke.row(stroke.rows() - 1) - stroke.row(0)).transpose();
      // Screen translation back to model space (the view is a rotation).
      const Eigen::RowVector3d t = (s.view.transpose() * Eigen::Vector3d(d.x(), d.y(), 0)).transpose();
      Eigen::MatrixXd T(Eigen::Index(s.handles.size()), 3);
      for (size_t k = 0; k < s.handles.size(); ++k) T.row(Eigen::Index(k)) = s.V.row(s.handles[k]) + t;
      return deform(s, s.handles, T, label, error);
    }
    case GestureOp::silhouette_edit: {
      std::vector<int> h;
      Eigen::MatrixXd T;
      if (!geom::silhouette_edit_targets(s.V, s.F, s.view, stroke, s.silhouette_max_distance, h, T, error)) return false;
      return deform(s, h, T, label, error);
    }
    case GestureOp::bulge:
    case GestureOp::depress: {
      if (s.handles.empty()) {
        error = "gesture_apply: mark handles before a bulge or depress";
        return false;
      }
      Eigen::MatrixXd T;
      const int level = a.op == GestureOp::bulge ? a.strength : -a.strength;
      if (!geom::bulge_targets(s.V, s.F, s.handles, level, geom::kBulgeStepCm, T, error)) return false;
      return deform(s, s.handles, T, label, error);
    }
  }
  error = "gesture_apply: unknown operation";
  return false;
}

}  // namespace s2f::engine
