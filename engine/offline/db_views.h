// Looking into the built database (`sketch2face db sample`, `db gallery`):
// the expression recipes by name, one interpolated face, and the gallery of
// one identity across expressions and exaggeration levels.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/face_model.h"
#include "engine/pictures.h"

namespace s2f::engine {

struct ExpressionName {
  std::string name;
  bool caricature;  // stronger than 1 or asymmetric
};
// The database's expressions in index order.
std::vector<ExpressionName> db_expressions();
// An expression by name or by index text; -1 with `error` when neither.
int db_expression_index(const std::string& text, std::string& error);

// Extra face `k` of the random u-v interpolations (interpolated.bin), through
// the bilinear model.
bool db_interpolated_face(const std::string& model_dir, long k, Eigen::MatrixXd& V, Eigen::MatrixXi& F,
                          std::string& error);

// One identity across 12 expressions (columns) and the 4 exaggeration levels
// (rows), 160 px tiles. `preview`: build just the identities up to `identity`
// from the ICT data instead of reading the model folder.
bool db_gallery_render(const std::string& model_dir, const std::string& ict_dir, int identity, bool preview,
                       Image& out, std::string& error);

}  // namespace s2f::engine
