// infer's additions kept apart from cmd_infer.cpp: --scan (any picture mapped
// onto the canvas, engine/sketch_scan.h), --fit (the face fitted to the
// drawing, engine/face_fit.h) and the --json details.
#pragma once
#include <string>

#include "engine/face_fit.h"
#include "engine/face_infer.h"
#include "ui/cli/json_out.h"

namespace s2f::cli {

// Maps `picture` onto the canvas (engine::sketch_scan_to_canvas); `scan_json`
// gets the mapping (infer --json's "scan").
bool infer_scan_sketch(const engine::FaceInfer& fi, const engine::Image& picture, engine::Image& sketch,
                       Json& scan_json, std::string& error);

// Fits r.V to the drawing (engine::face_fit_drawing) and updates r.sketch_px;
// `fit_json` gets the fit's report and time (infer --json's "fit").
bool infer_fit_face(const engine::FaceInfer& fi, const engine::FaceFit& fit, const engine::Image& sketch,
                    engine::FaceInferResult& r, Json& fit_json, std::string& error);

// The JSON members u, v, the labels found and the stage times (ms).
Json infer_details_json(const engine::Image& sketch, const engine::FaceInferResult& r,
                        const engine::FaceInferStages& st, const geom::SketchLines& snapped);

}  // namespace s2f::cli
