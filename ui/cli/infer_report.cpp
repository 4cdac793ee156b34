#include "ui/cli/infer_report.h"

#include <cstdio>

#include "engine/sketch_scan.h"
#include "ui/cli/json_out.h"

namespace s2f::cli {

bool infer_scan_sketch(const engine::FaceInfer& fi, const engine::Image& picture, engine::Image& sketch,
                       std::string& scan_json, std::string& error) {
  double box[4];
  engine::sketch_face_box(fi, box);
  engine::SketchScan f;
  if (!engine::sketch_scan_to_canvas(picture, box, sketch, f, error)) return false;
  char b[400];
  std::snprintf(b, sizeof b,
                "\"scan\": {\"picture\": [%d, %d], \"threshold\": %d, \"inverted\": %s, \"ink_box\": [%d, %d, %d, %d], "
                "\"scale\": %.4f, \"canvas_box\": [%.1f, %.1f, %.1f, %.1f]}, ",
                picture.width, picture.height, f.threshold, f.inverted ? "true" : "false", f.box[0], f.box[1], f.box[2],
                f.box[3], f.scale, f.target[0], f.target[1], f.target[2], f.target[3]);
  scan_json = b;
  return true;
}

bool infer_fit_face(const engine::FaceInfer& fi, const engine::FaceFit& fit, const engine::Image& sketch,
                    const geom::SketchLines& snapped, engine::FaceInferResult& r, std::string& fit_json,
                    std::string& error) {
  engine::FaceFitReport rep;
  Eigen::MatrixXd U;
  if (!engine::face_fit(fit, fi.handles, sketch, snapped, r.V, U, rep, error)) return false;
  const double before = r.sketch_px;
  r.V = std::move(U);
  if (!engine::face_sketch_distance(fi.handles, r.V, sketch, r.sketch_px, error)) return false;
  char b[400];
  std::snprintf(b, sizeof b,
                "\"fit\": {\"points\": %d, \"on_ink\": %d, \"trusted\": %d, \"vertices_moved\": %d, "
                "\"mean_move_px\": %.3f, \"max_move_px\": %.3f, \"sketch_distance_px_before\": %.3f, \"ms\": %.3f}, ",
                rep.points, rep.on_ink, rep.trusted, rep.vertices_moved, rep.mean_move_px, rep.max_move_px, before, rep.ms);
  fit_json = b;
  return true;
}

std::string infer_details_json(const engine::Image& sketch, const engine::FaceInferResult& r,
                               const engine::FaceInferStages& st, const geom::SketchLines& snapped) {
  std::string out = ", \"u\": " + json_floats(r.u) + ", \"v\": " + json_floats(r.v) + ", \"labels_found\": [";
  const std::vector<std::string> labels = engine::sketch_labels_found(sketch, snapped);
  for (size_t k = 0; k < labels.size(); ++k) out += (k ? ", \"" : "\"") + labels[k] + "\"";
  char b[300];
  std::snprintf(b, sizeof b,
                "], \"ms\": {\"input\": %.3f, \"networks\": %.3f, \"bilinear\": %.3f, \"snap\": %.3f, "
                "\"shape_fit\": %.3f, \"distance\": %.3f}",
                st.input, st.networks, st.bilinear, st.snap, st.shape_fit, st.distance);
  return out + b;
}

}  // namespace s2f::cli
