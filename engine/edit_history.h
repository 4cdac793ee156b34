// Undo and redo of mesh edits (paper 3.3: the left/right arrow gestures).
// Each edit is kept as a sparse diff, the vertices it changed with their
// positions before and after, so a local edit of a few hundred vertices
// costs a few kilobytes and undo/redo restore positions bit for bit.
#pragma once
#include <Eigen/Core>
#include <deque>
#include <string>
#include <vector>

namespace s2f::engine {

struct MeshEdit {
  std::string label;             // what the edit was ("bulge 2", "silhouette", ...)
  std::vector<int> vertices;     // #C changed vertex ids, ascending
  Eigen::MatrixXd before, after; // #C by 3 positions
};

struct EditHistory {
  std::deque<MeshEdit> done;     // oldest first; back() is undone next
  std::vector<MeshEdit> undone;  // back() is redone next
  size_t max_edits = 200;        // oldest edits are dropped beyond this
  int n_vertices = -1;           // #V of the meshes recorded (-1: none yet)
};

// Records the edit that turned `before` into `after` (#V by 3 each) and
// clears the redo list. An edit that changes nothing is not recorded
// (returns true). Refuses meshes of different sizes or with NaN.
bool edit_history_record(EditHistory& h, const Eigen::MatrixXd& before, const Eigen::MatrixXd& after,
                         const std::string& label, std::string& error);

// Undoes the last edit on V (#V by 3). Refuses when there is nothing to undo
// or when V is not the mesh the edit left (changed behind the history's
// back); V is untouched then.
bool edit_history_undo(EditHistory& h, Eigen::MatrixXd& V, std::string& error);

// Redoes the last undone edit on V, with the same checks.
bool edit_history_redo(EditHistory& h, Eigen::MatrixXd& V, std::string& error);

inline bool edit_history_can_undo(const EditHistory& h) { return !h.done.empty(); }
inline bool edit_history_can_redo(const EditHistory& h) { return !h.undone.empty(); }

}  // namespace s2f::engine
