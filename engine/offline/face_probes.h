// Linear probes: how much of a new face each kind of shape input holds. A
// ridge regression from the input to the whole mesh, fitted on fresh
// training faces and scored on the new-face split, bounds what a network
// reading that input can do without learning more than a linear map: the
// exact x, y of the curve-handle vertices (what the labelled drawing would
// give with known correspondence), the labelled curves' samples (what
// `shape_samples` keeps of the lines: arc length, no correspondence) and
// the 66-number shape code (their bilinear fit to the database's shape
// model), each from render's clean and augmented lines.
#pragma once
#include <string>
#include <vector>

#include "engine/offline/face_eval.h"

namespace s2f::engine {

struct FaceProbe {
  std::string input;   // handles_xy, curve_samples, shape_code
  std::string lines;   // exact, exact+0.5mm, clean, augmented
  int features = 0;    // numbers the regression reads
  FaceEvalResult result;
};

struct FaceProbeOptions {
  int variants = 2;      // training sketches per fresh face (augmented, with drawing conventions)
  double ridge = 1e-4;   // relative to the mean diagonal of X'X
  int threads = 2;
  uint64_t seed = 1;     // the training sketches' augmentation
};

// Needs `d` loaded with fresh training faces (the regression's data) and the
// new-face split (its test). False with `error` when either is empty.
bool face_probes(const FaceData& d, const FaceProbeOptions& o, std::vector<FaceProbe>& out, std::string& error);

}  // namespace s2f::engine
