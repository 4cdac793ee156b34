#include "engine/edit_history.h"

namespace s2f::engine {

bool edit_history_record(EditHistory& h, const Eigen::MatrixXd& before, const Eigen::MatrixXd& after,
                         const std::string& label, std::string& error) {
  if (before.rows() != after.rows() || before.cols() != 3 || after.cols() != 3) {
    error = "edit_history_record: before and after must both be #V by 3";
    return false;
  }
  if (h.n_vertices >= 0 && before.rows() != h.n_vertices) {
    error = "edit_history_record: mesh has " + std::to_string(before.rows()) +
            " vertices, the history holds edits of " + std::to_string(h.n_vertices);
    return false;
  }
  if (!before.allFinite() || !after.allFinite()) {
    error = "edit_history_record: mesh contains NaN or inf";
    return false;
  }
  MeshEdit e;
  e.label = label;
  for (Eigen::Index v = 0; v < before.rows(); ++v)
    if ((before.row(v).array() != after.row(v).array()).any()) e.vertices.push_back(int(v));
  if (e.vertices.empty()) return true;
  e.before.resize(Eigen::Index(e.vertices.size()), 3);
  e.after.resize(Eigen::Index(e.vertices.size()), 3);
  for (size_t k = 0; k < e.vertices.size(); ++k) {
    e.before.row(Eigen::Index(k)) = before.row(e.vertices[k]);
    e.after.row(Eigen::Index(k)) = after.row(e.vertices[k]);
  }
  h.n_vertices = int(before.rows());
  h.done.push_back(std::move(e));
  h.undone.clear();
  while (h.done.size() > h.max_edits) h.done.pop_front();
  return true;
}

namespace {

// Moves V from `from` to `to` over e.vertices if V matches `from` there.
bool apply(const MeshEdit& e, const Eigen::MatrixXd& from, const Eigen::MatrixXd& to,
           Eigen::MatrixXd& V, int n_vertices, const char* what, std::string& error) {
  if (V.rows() != n_vertices || V.cols() != 3) {
    error = std::string(what) + ": mesh is not the size of the recorded edits";
    return false;
  }
  for (size_t k = 0; k < e.vertices.size(); ++k)
    if ((V.row(e.vertices[k]).array() != from.row(Eigen::Index(k)).array()).any()) {
      error = std::string(what) + ": the mesh was changed outside the history (vertex " +
              std::to_string(e.vertices[k]) + "), refusing to mix states";
      return false;
    }
  for (size_t k = 0; k < e.vertices.size(); ++k) V.row(e.vertices[k]) = to.row(Eigen::Index(k));
  return true;
}

}  // namespace

bool edit_history_undo(EditHistory& h, Eigen::MatrixXd& V, std::string& error) {
  if (h.done.empty()) {
    error = "edit_history_undo: nothing to undo";
    return false;
  }
  const MeshEdit& e = h.done.back();
  if (!apply(e, e.after, e.before, V, h.n_vertices, "edit_history_undo", error)) return false;
  h.undone.push_back(std::move(h.done.back()));
  h.done.pop_back();
  return true;
}

bool edit_history_redo(EditHistory& h, Eigen::MatrixXd& V, std::string& error) {
  if (h.undone.empty()) {
    error = "edit_history_redo: nothing to redo";
    return false;
  }
  const MeshEdit& e = h.undone.back();
  if (!apply(e, e.before, e.after, V, h.n_vertices, "edit_history_redo", error)) return false;
  h.done.push_back(std::move(h.undone.back()));
  h.undone.pop_back();
  return true;
}

}  // namespace s2f::engine
