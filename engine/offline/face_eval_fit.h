// The whole run-time path on the test sketches, with and without the fit to
// the drawing (engine/face_fit.h): what `eval --fit` adds to the table. The
// networks' own rows (face_eval.h) read the true curves' shape code; these
// rows snap it from the drawing as `infer` does, so they are the faces a
// user gets.
#pragma once
#include <string>

#include "engine/face_fit.h"
#include "engine/face_infer.h"
#include "engine/offline/face_eval.h"

namespace s2f::engine {

// face_infer_staged on every sketch of `set` (one thread, fi's networks);
// with `fit`, face_fit after it (fitted row, `fitted`). `plain` is always
// filled; ms_mean is the time per sketch, fit included in `fitted`.
bool face_evaluate_infer(const FaceData& d, FaceInfer& fi, const FaceFit* fit, const SketchSet& set,
                         FaceEvalResult& plain, FaceEvalResult& fitted, std::string& error);

}  // namespace s2f::engine
