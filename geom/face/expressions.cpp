#include "geom/face/expressions.h"

namespace s2f::geom {

namespace {

using W = std::vector<std::pair<std::string, double>>;

// Both sides of a symmetric ARKit shape at weight w.
void both(W& w, const std::string& base, double v) {
  w.emplace_back(base + "_L", v);
  w.emplace_back(base + "_R", v);
}

ExpressionRecipe make(const std::string& name, bool caricature, std::initializer_list<std::pair<std::string, double>> single,
                      std::initializer_list<std::pair<std::string, double>> sym = {}) {
  ExpressionRecipe r{name, caricature, W(single)};
  for (const auto& [base, v] : sym) both(r.weights, base, v);
  return r;
}

std::vector<ExpressionRecipe> build() {
  std::vector<ExpressionRecipe> r;
  // Everyday: clearly different from each other so their sketches differ.
  r.push_back(make("neutral", false, {}));
  r.push_back(make("smile", false, {}, {{"mouthSmile", 0.9}, {"cheekSquint", 0.4}, {"eyeSquint", 0.2}}));
  r.push_back(make("laugh", false, {{"jawOpen", 0.45}},
                   {{"mouthSmile", 1.0}, {"cheekSquint", 0.6}, {"eyeSquint", 0.4}, {"mouthUpperUp", 0.3}}));
  r.push_back(make("surprise", false, {{"jawOpen", 0.5}, {"mouthFunnel", 0.2}},
                   {{"browInnerUp", 1.0}, {"browOuterUp", 0.9}, {"eyeWide", 0.8}}));
  r.push_back(make("sad", false, {{"mouthShrugLower", 0.4}},
                   {{"browInnerUp", 0.8}, {"mouthFrown", 0.8}, {"eyeSquint", 0.2}}));
  r.push_back(make("angry", false, {},
                   {{"browDown", 1.0}, {"eyeSquint", 0.5}, {"noseSneer", 0.5}, {"mouthPress", 0.5}, {"mouthFrown", 0.3}}));
  r.push_back(make("disgust", false, {{"mouthShrugUpper", 0.3}},
                   {{"noseSneer", 1.0}, {"mouthUpperUp", 0.7}, {"browDown", 0.5}, {"cheekSquint", 0.4}}));
  r.push_back(make("fear", false, {{"jawOpen", 0.2}},
                   {{"browInnerUp", 1.0}, {"browOuterUp", 0.3}, {"eyeWide", 1.0}, {"mouthStretch", 0.7}}));
  r.push_back(make("pout", false, {{"mouthPucker", 1.0}, {"mouthFunnel", 0.3}, {"mouthShrugUpper", 0.3}}));
  r.push_back(make("eyes_shut", false, {}, {{"eyeBlink", 1.0}}));
  r.push_back(make("jaw_open", false, {{"jawOpen", 1.0}}));
  // Caricature-style: stronger than 1 and asymmetric.
  r.push_back(make("wink_left", true, {{"eyeBlink_L", 1.2}, {"cheekSquint_L", 0.9}, {"mouthSmile_L", 1.3},
                                       {"mouthSmile_R", 0.4}, {"browDown_L", 0.6}}));
  r.push_back(make("smirk_right", true, {{"mouthSmile_R", 1.5}, {"mouthDimple_R", 1.0}, {"cheekSquint_R", 0.8},
                                         {"mouthRight", 0.5}, {"eyeSquint_R", 0.4}}));
  r.push_back(make("brow_up_left", true, {{"browOuterUp_L", 1.6}, {"browInnerUp_L", 1.2}, {"eyeWide_L", 0.8},
                                          {"browDown_R", 0.7}, {"eyeSquint_R", 0.3}}));
  r.push_back(make("cheek_puff", true, {{"cheekPuff_L", 1.6}, {"cheekPuff_R", 1.1}, {"mouthPress_L", 0.5},
                                        {"mouthClose", 0.3}}));
  r.push_back(make("funnel", true, {{"mouthFunnel", 1.5}, {"jawOpen", 0.3}, {"mouthLeft", 0.3},
                                    {"browInnerUp_L", 0.5}}));
  r.push_back(make("sneer_left", true, {{"noseSneer_L", 1.6}, {"mouthUpperUp_L", 1.3}, {"eyeSquint_L", 0.6},
                                        {"browDown_L", 0.8}, {"cheekSquint_L", 0.5}}));
  r.push_back(make("grin", true, {{"mouthStretch_L", 1.3}, {"mouthStretch_R", 1.0}, {"mouthSmile_L", 1.2},
                                  {"mouthSmile_R", 1.0}, {"jawOpen", 0.2}, {"cheekSquint_L", 0.6}}));
  r.push_back(make("scream", true, {{"jawOpen", 1.3}, {"mouthStretch_L", 0.8}, {"mouthStretch_R", 1.1},
                                    {"browInnerUp_L", 1.3}, {"browInnerUp_R", 1.1}, {"eyeWide_L", 1.2},
                                    {"eyeWide_R", 1.0}}));
  r.push_back(make("grimace_left", true, {{"jawLeft", 1.2}, {"mouthLeft", 1.2}, {"mouthFrown_R", 1.1},
                                          {"eyeSquint_L", 0.5}, {"browDown_R", 0.5}}));
  r.push_back(make("kiss", true, {{"mouthPucker", 1.6}, {"mouthFunnel", 0.5}, {"eyeBlink_L", 0.6},
                                  {"eyeBlink_R", 0.4}, {"mouthRight", 0.3}}));
  r.push_back(make("frown", true, {{"mouthFrown_L", 1.5}, {"mouthFrown_R", 1.2}, {"browDown_L", 1.3},
                                   {"browDown_R", 1.0}, {"mouthShrugLower", 1.2}}));
  r.push_back(make("squint_grin_right", true, {{"eyeSquint_R", 1.5}, {"cheekSquint_R", 1.4}, {"mouthSmile_R", 1.6},
                                               {"mouthSmile_L", 0.5}, {"browDown_R", 0.4}}));
  r.push_back(make("lip_roll", true, {{"mouthRollLower", 1.3}, {"mouthRollUpper", 0.8}, {"browInnerUp_L", 0.8},
                                      {"browInnerUp_R", 0.5}, {"mouthPress_R", 0.6}}));
  r.push_back(make("shock_left", true, {{"jawOpen", 1.2}, {"jawRight", 0.5}, {"eyeWide_L", 1.4},
                                        {"browOuterUp_L", 1.3}, {"browInnerUp_L", 1.0}, {"eyeWide_R", 0.6}}));
  return r;
}

}  // namespace

const std::vector<ExpressionRecipe>& expression_recipes() {
  static const std::vector<ExpressionRecipe> recipes = build();
  return recipes;
}

bool expression_weights(const IctModel& model, const ExpressionRecipe& recipe,
                        Eigen::VectorXd& weights, std::string& error) {
  weights = Eigen::VectorXd::Zero(model.n_expression);
  for (const auto& [name, w] : recipe.weights) {
    const int j = model.expression_index(name);
    if (j < 0) {
      error = "expression '" + recipe.name + "' uses '" + name + "', which the ICT model lacks";
      return false;
    }
    weights(j - model.n_identity) += w;
  }
  return true;
}

}  // namespace s2f::geom
