#include "ui/cli/infer_report.h"

#include <cstdio>

#include "engine/sketch_scan.h"
#include "ui/cli/json_out.h"

namespace s2f::cli {

bool infer_scan_sketch(const engine::FaceInfer& fi, const engine::Image& picture, engine::Image& sketch,
                       Json& scan_json, std::string& error) {
  double box[4];
  engine::sketch_face_box(fi, box);
  engine::SketchScan f;
  if (!engine::sketch_scan_to_canvas(picture, box, sketch, f, error)) return false;
  Json canvas_box = Json::array();
  for (int k = 0; k < 4; ++k) canvas_box.push_back(json_fixed(f.target[k], 1));
  scan_json = {{"picture", {picture.width, picture.height}}, {"threshold", f.threshold}, {"inverted", f.inverted},
               {"ink_box", {f.box[0], f.box[1], f.box[2], f.box[3]}}, {"scale", json_fixed(f.scale, 4)},
               {"canvas_box", canvas_box}};
  return true;
}

bool infer_fit_face(const engine::FaceInfer& fi, const engine::FaceFit& fit, const engine::Image& sketch,
                    engine::FaceInferResult& r, Json& fit_json, std::string& error) {
  engine::FaceFitReport rep;
  Eigen::MatrixXd U;
  if (!engine::face_fit_drawing(fi, fit, sketch, r, U, rep, error)) return false;
  const double before = r.sketch_px;
  r.V = std::move(U);
  if (!engine::face_sketch_distance(fi.handles, r.V, sketch, r.sketch_px, error)) return false;
  fit_json = {{"points", rep.points}, {"on_ink", rep.on_ink}, {"trusted", rep.trusted},
              {"model_rounds", rep.model_rounds}, {"vertices_moved", rep.vertices_moved}, {"mean_move_px", json_fixed(rep.mean_move_px, 3)},
              {"max_move_px", json_fixed(rep.max_move_px, 3)}, {"sketch_distance_px_before", json_fixed(before, 3)},
              {"ms", json_fixed(rep.ms, 3)}};
  // The outline's reading: the silhouette, or the jaw where the drawn outline lies inside the head.
  fit_json["outline"] = {{"read_as", rep.jaw_outline ? "jaw" : "silhouette"},
                         {"silhouette_px", json_fixed(rep.outline_px, 3)}, {"jaw_px", json_fixed(rep.jaw_outline_px, 3)}};
  // The drawing's placement read before the rounds.
  engine::PlacementRead p;
  if (engine::face_fit_placement_read(rep.prealign, p))
    fit_json["placement_read"] = {{"shift_px", {json_fixed(p.shift_px[0], 2), json_fixed(p.shift_px[1], 2)}},
                                  {"scale", json_fixed(p.scale, 4)}, {"roll_deg", json_fixed(p.roll_deg, 2)},
                                  {"yaw_deg", json_fixed(p.yaw_deg, 2)}, {"pitch_deg", json_fixed(p.pitch_deg, 2)}};
  return true;
}

Json infer_details_json(const engine::Image& sketch, const engine::FaceInferResult& r,
                        const engine::FaceInferStages& st, const geom::SketchLines& snapped) {
  return {{"u", json_floats(r.u)}, {"v", json_floats(r.v)}, {"labels_found", engine::sketch_labels_found(sketch, snapped)},
          {"ms", {{"input", json_fixed(st.input, 3)}, {"networks", json_fixed(st.networks, 3)},
                  {"bilinear", json_fixed(st.bilinear, 3)}, {"snap", json_fixed(st.snap, 3)},
                  {"shape_fit", json_fixed(st.shape_fit, 3)}, {"distance", json_fixed(st.distance, 3)}}}};
}

}  // namespace s2f::cli
