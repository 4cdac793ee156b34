// What each pen gesture does (paper 3.3; docs/gestures.md): the one
// table the engine calls, and the refinement state the operations act on.
//
//   line        -> XY move of the marked handles (the stroke's start-to-end
//                  translation), or, with no handle marked, silhouette editing
//                  (Nealen et al. 2007) towards the line
//   region      -> the lasso becomes the region of interest (outside fixed)
//   left arrow  -> undo             right arrow -> redo
//   up roll k   -> bulge strength k depress  <- down roll k   (k = 1..3)
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/edit_history.h"
#include "engine/gesture_classes.h"
#include "geom/deform/laplacian_deform.h"

namespace s2f::engine {

enum class GestureOp { move_handles, silhouette_edit, set_region, undo, redo, bulge, depress };
const char* gesture_op_name(GestureOp op);

struct GestureAction {
  GestureOp op;
  int strength;  // 1..3 for bulge / depress, 0 otherwise
};

// The table. `handles_marked`: whether handle vertices are selected (decides
// what a line means).
GestureAction gesture_action(Gesture g, bool handles_marked);

// The mesh being refined and the selections the gestures act on.
struct RefineState {
  Eigen::MatrixXd V;         // #V by 3 current mesh (cm)
  Eigen::MatrixXi F;         // #F by 3
  Eigen::MatrixXd V_ref;     // #V by 3 reference for the Laplacian (the template)
  Eigen::Matrix3d view = Eigen::Matrix3d::Identity();  // ortho_view(yaw)
  std::vector<int> handles;  // marked handle vertices, ascending
  std::vector<int> region;   // region of interest, ascending (empty: around the handles, below)
  EditHistory history;
  int rotation_iterations = 1;      // ARAP rounds per Laplacian edit
  double silhouette_max_distance = 3.0;  // cm from the silhouette to a line's ends
  // With no lasso, an edit reaches this far (geodesic cm on V_ref) beyond its
  // handles and the rest stays: over the whole mesh the Laplacian carries the
  // handles' move to every vertex (bulging the nose tip moved the back of the
  // head by 1.8 cm, and a line dragged the whole head along).
  double auto_region_cm = 3.0;
  // Factor cache: reused while the handle set and region stay the same.
  geom::LaplacianDeformData deform;
  std::vector<int> deform_handles, deform_region;
  bool deform_valid = false;
  std::vector<int> auto_handles, auto_region;  // the last automatic region and its handles
};

// Applies gesture `g` drawn as `stroke` (#P by 2 screen points in cm, in the
// state's view: x right, y up) to `s`: edits go through the Laplacian
// deformation and are recorded in the history. False with `error` when the
// operation cannot apply (no handles for a bulge, nothing to undo, a lasso
// around nothing, ...); `s` is unchanged then.
bool gesture_apply(Gesture g, const Eigen::MatrixXd& stroke, RefineState& s, std::string& error);

}  // namespace s2f::engine
