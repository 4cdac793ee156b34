// The database's 25 expressions as ARKit-blendshape recipes over the ICT
// expression shapes: 11 everyday ones (neutral first) and 14 caricature-style
// ones (some weight above 1, left and right different).
#pragma once
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "geom/face/ict_model.h"

namespace s2f::geom {

struct ExpressionRecipe {
  std::string name;
  bool caricature;
  std::vector<std::pair<std::string, double>> weights;  // ICT expression name, weight
};

// The 25 recipes, in database order.
const std::vector<ExpressionRecipe>& expression_recipes();

// Expression weights (model.n_expression) of a recipe; false when it names an
// expression the model lacks.
bool expression_weights(const IctModel& model, const ExpressionRecipe& recipe,
                        Eigen::VectorXd& weights, std::string& error);

}  // namespace s2f::geom
