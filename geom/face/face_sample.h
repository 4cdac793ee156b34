// Faces drawn afresh from the ICT model, not from the database grid: a new
// identity (100 weights, ordinary N(0, 1) or stronger), an expression that is
// a sparse random mixture of the 53 blendshapes (or one of the named recipes
// at a random intensity), and a continuous exaggeration level. Face `index`
// of a stream depends only on (stream seed, index), so sets of any size and
// any thread count give the same faces, and streams with different seeds
// (training, test) share no identity.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "geom/face/exaggerate.h"
#include "geom/face/ict_model.h"

namespace s2f::geom {

struct FaceSampleSpec {
  uint64_t seed = 1;
  double strong_fraction = 0.25;           // identities drawn N(0, sigma^2), sigma in strong_sigma
  double strong_sigma[2] = {1.3, 2.3};
  double neutral_fraction = 0.08;          // no expression at all
  double recipe_fraction = 0.2;            // one named recipe, scaled by recipe_scale
  double recipe_scale[2] = {0.4, 1.1};
  int max_blendshapes = 4;                 // else 1..max_blendshapes random blendshapes
  double intensity[2] = {0.2, 1.0};        // weight of each mixed blendshape
  double exaggerated_fraction = 0.25;      // Sela exaggeration (as the database's levels)
  double exaggeration[2] = {1.05, 1.5};    // its factor, continuous
};

struct FaceSample {
  Eigen::VectorXd identity;    // n_identity ICT weights
  Eigen::VectorXd expression;  // n_expression ICT weights
  double sigma = 1;            // the identity's scale
  double exaggeration = 1;     // 1: none
  int recipe = -1;             // the named recipe used, or -1
};

// Face `index` of the stream `spec.seed`.
FaceSample face_sample(const IctModel& ict, const FaceSampleSpec& spec, long index);

// Its template mesh (#T by 3, cm). `ex` (exaggerate_precompute on the neutral
// template with face_sample_held_vertices) is needed when s.exaggeration != 1.
Eigen::MatrixXd face_sample_mesh(const IctModel& ict, const ExaggerateData* ex, const FaceSample& s);

// The Poisson system of the exaggeration, set up as the database does.
bool face_sample_exaggeration(const IctModel& ict, ExaggerateData& ex, std::string& error);

}  // namespace s2f::geom
