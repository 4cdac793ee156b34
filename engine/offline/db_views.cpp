#include "engine/offline/db_views.h"

#include <cstdlib>

#include "engine/offline/db_build.h"
#include "geom/face/expressions.h"
#include "geom/face/face_database.h"
#include "geom/face/ict_model.h"

namespace s2f::engine {

std::vector<ExpressionName> db_expressions() {
  std::vector<ExpressionName> out;
  for (const auto& r : geom::expression_recipes()) out.push_back({r.name, r.caricature});
  return out;
}

int db_expression_index(const std::string& text, std::string& error) {
  const auto& rec = geom::expression_recipes();
  for (size_t e = 0; e < rec.size(); ++e)
    if (rec[e].name == text) return int(e);
  char* end = nullptr;
  const long e = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end || e < 0 || e >= long(rec.size())) {
    error = "unknown expression '" + text + "': a name or 0.." + std::to_string(rec.size() - 1) +
            " (see db sample --list)";
    return -1;
  }
  return int(e);
}

bool db_interpolated_face(const std::string& dir, long k, Eigen::MatrixXd& V, Eigen::MatrixXi& F,
                          std::string& error) {
  FaceModel model;
  Eigen::MatrixXf U, W;
  if (!face_model_load(dir, model, error) || !read_interpolated(dir + "/interpolated.bin", U, W, error)) return false;
  if (k < 0 || k >= U.rows()) {
    error = "--interpolated must be 0.." + std::to_string(U.rows() - 1);
    return false;
  }
  V = face_model_vertices(model, U.row(k).transpose(), W.row(k).transpose());
  F = model.F;
  return true;
}

bool db_gallery_render(const std::string& dir, const std::string& ict_dir_cli, int identity, bool preview,
                       Image& out, std::string& error) {
  Eigen::MatrixXi F;
  geom::FaceDatabase db;
  if (preview) {
    std::string ict_dir;
    geom::IctModel ict;
    geom::FaceDatabaseSpec spec;
    spec.n_identities = identity + 1;
    if (!geom::ict_locate(ict_dir_cli, ict_dir, error) || !geom::ict_load(ict_dir, ict, error) ||
        !geom::face_database_build(ict, spec, db, error))
      return false;
    F = geom::ict_template_faces(ict);
  } else {
    FaceModel model;
    if (!face_model_load(dir, model, error) || !db_check_pack(dir, error)) return false;
    F = model.F;
  }
  const int columns[] = {0, 1, 2, 3, 5, 9, 11, 13, 14, 16, 19, 24};
  const int n_cols = int(sizeof columns / sizeof columns[0]), levels = 4, tile = 160;
  out = Image(n_cols * tile, levels * tile, 3, 255);
  for (int l = 1; l <= levels; ++l)
    for (int c = 0; c < n_cols; ++c) {
      Eigen::MatrixXd V;
      if (preview) {
        const float* m = db.mesh(db.row(identity, l - 1), columns[c]);
        V = vertices_from_coords(m, geom::kTemplateVertices);
      } else if (!db_read_mesh(dir, identity, columns[c], l, V, error)) {
        return false;
      }
      ShadedView view;
      view.yaw_degrees = 25;
      view.center_y = 1;
      view.pixels_per_cm = 7.5;
      paste_image(shaded_view(V, F, tile, tile, view), c * tile, (l - 1) * tile, out);
    }
  return true;
}

}  // namespace s2f::engine
