// infer's additions kept apart from cmd_infer.cpp: --fit (any picture mapped
// onto the canvas, engine/sketch_fit.h) and the --json details.
#pragma once
#include <string>

#include "engine/face_infer.h"

namespace s2f::cli {

// Maps `picture` onto the canvas (engine::sketch_fit_to_canvas); `fit_json`
// gets the mapping as a JSON member ("fit": {...}).
bool infer_fit_sketch(const engine::FaceInfer& fi, const engine::Image& picture, engine::Image& sketch,
                      std::string& fit_json, std::string& error);

// JSON members: u, v, the labels found, stage times (ms) and the distance.
std::string infer_details_json(const engine::Image& sketch, const engine::FaceInferResult& r,
                               const engine::FaceInferStages& st, const geom::SketchLines& snapped);

}  // namespace s2f::cli
