// sketch2face infer: a sketch PNG to a face mesh through the shipped networks.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/face_fit.h"
#include "engine/face_infer.h"
#include "engine/model_folder.h"
#include "ui/cli/args.h"
#include "ui/cli/commands.h"
#include "ui/cli/infer_report.h"
#include "ui/cli/session_report.h"

namespace s2f::cli {

namespace {

const char kHelp[] =
    "usage: sketch2face infer SKETCH.png -o FACE.obj [--picture FACE.png] [--model DIR]\n"
    "                         [--pixel FILE] [--shape FILE] [--snap-rounds N] [--pixel-only]\n"
    "                         [--no-fit] [--one-line-mouth] [--scan] [--json]\n"
    "  SKETCH.png: 256 x 256, dark lines on white, in the canvas convention of\n"
    "  docs/system.md. Freehand lines carry no labels, so the shape code comes from a\n"
    "  first pass: PixelCNN (--pixel, default weights/pixel_cnn.s2fw) gives a face,\n"
    "  its curve handles are projected, snapped onto the drawn lines within 5 px\n"
    "  and encoded as the shape code, and PixelShapeCNN (--shape, default\n"
    "  weights/pixel_shape_cnn.s2fw, trained on that input) reads the sketch with\n"
    "  that code; N rounds (default 1), each further one snapping from the face\n"
    "  before (0: one round, no snapping). --pixel-only stops after the first\n"
    "  pass. FACE.obj is in the\n"
    "  template's vertex order (ICT centimetres); --picture draws the sketch, the\n"
    "  face's projected curve handles over it (red), and the face seen from the\n"
    "  front and from the side. It reports how far the face's projected curve\n"
    "  handles lie from the sketch's lines (symmetric mean distance, pixels),\n"
    "  beside the same for the template face.\n"
    "  infer SESSION.json -o FACE.obj|.ply|.glb|.gltf [--json] replays a session file\n"
    "  (docs/session_format.md) and writes its face; .glb is glTF binary, .gltf glTF JSON.\n"
    "  --scan: a picture of any size, dark lines on light or light on dark, is mapped\n"
    "  onto the canvas (Otsu threshold, the minority class is ink, its bounding box\n"
    "  scaled onto the template face's box and centred; engine/sketch_scan.h).\n"
    "  After the networks the face is fitted to the drawing: refitted in ICT's linear\n"
    "  face space (the model folder's linear_model.bin) so its projected curve\n"
    "  handles lie on the drawn lines they snap to, point to line, under ICT's prior\n"
    "  centred on the networks' face, 5 rounds of snapping (only points on ink, bad\n"
    "  snaps refused; engine/face_fit.h), after the drawing's placement (shift,\n"
    "  scale, turn) is read from snaps within 10 px. Depth follows what the drawn\n"
    "  x, y say of it. Where the drawn outline lies off the fitted silhouette (as\n"
    "  placed on the drawing) by over 1 px, the fit is also run with the jaw contour\n"
    "  as the outline, and kept when its outline lies nearer the ink by 1 px (a face\n"
    "  drawn with its jaw line as the outline).\n"
    "  It is the default (it brought the faces nearer in every independent\n"
    "  drawing style); --no-fit keeps the networks' face, --fit says the default\n"
    "  explicitly; with --pixel-only the PixelCNN's face is fitted the same way.\n"
    "  --one-line-mouth: a mouth drawn as one line is read as closed, and the fit\n"
    "  closes an open mouth onto it, as the app does (off here: other hands draw\n"
    "  open mouths as one line too).\n"
    "  --json adds u, v, the curves found on the drawing and the stage times (ms),\n"
    "  and the fit's report: its points, the outline's reading, and the placement\n"
    "  read (shift in canvas px, scale, roll, yaw and pitch in degrees).\n";

std::string weights_path(const char* name) { return engine::weights_folder() + "/" + name; }

}  // namespace

int cmd_infer(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 1, {"-o", "--out", "--picture", "--model", "--pixel", "--shape", "--snap-rounds"},
                  {"--pixel-only", "--fit", "--no-fit", "--one-line-mouth", "--scan", "--json", "--help"}, a, error, 1))
    return fail("infer", error, kExitUsage);
  if (a.has("--help")) return std::printf("%s", kHelp), 0;
  if (a.positional.size() != 1) return fail("infer", "give one sketch PNG (see --help)", 2);
  if (is_session_file(a.positional[0])) return infer_session(argc, argv);
  std::string out;
  const bool one_output = output_option(a, out, error);
  if (out.empty()) return fail("infer", "give the output mesh with -o FACE.obj", 2);
  if (!one_output) return fail("infer", error, 2);
  const std::string pic = a.get("--picture");
  if (!mesh_output_writable(out, error) || (!pic.empty() && !output_writable(pic, error))) return fail("infer", error);
  if (!pic.empty() && same_file(pic, out)) return fail("infer", "--picture and -o name the same file", 2);
  for (const std::string& o : {out, pic})
    if (!o.empty() && same_file(o, a.positional[0]))
      return fail("infer", o + " is the input sketch: choose another output name", 2);
  engine::Image sketch;
  if (!engine::read_image(a.positional[0], 1, sketch, error)) return fail("infer", error, kExitBadInput);
  // A --scan picture of any size is mapped onto the canvas first, then checked.
  auto check_plausible = [&]() {
    std::string note;
    if (!engine::sketch_check_plausible(sketch, note, error)) return false;
    if (!note.empty()) std::fprintf(stderr, "infer: %s: %s\n", a.positional[0].c_str(), note.c_str());
    return true;
  };
  if (!a.has("--scan") && !check_plausible()) return fail("infer", a.positional[0] + ": " + error, kExitBadInput);
  const bool two_pass = !a.has("--pixel-only");
  if (a.has("--fit") && a.has("--no-fit")) return fail("infer", "give --fit or --no-fit, not both", 2);
  const bool fit_face = !a.has("--no-fit");
  if (a.has("--one-line-mouth") && !fit_face) return fail("infer", "--one-line-mouth is the fit's: not with --no-fit", 2);
  engine::FaceInfer fi;
  const std::string rounds = a.get("--snap-rounds", std::to_string(fi.snap_rounds));
  char* end = nullptr;
  const long nr = std::strtol(rounds.c_str(), &end, 10);
  if (rounds.empty() || *end || nr < 0 || nr > 10 || rounds[0] == ' ')
    return fail("infer", "--snap-rounds takes 0 to 10, got '" + rounds + "'", 2);
  fi.snap_rounds = int(nr);
  if (!engine::face_infer_load(engine::model_folder(a.get("--model")), a.get("--pixel", weights_path("pixel_cnn.s2fw")),
                               two_pass ? a.get("--shape", weights_path("pixel_shape_cnn.s2fw")) : "", fi, error))
    return fail("infer", error);
  engine::FaceFit fit;
  fit.params.one_line_mouth = a.has("--one-line-mouth");
  if (fit_face && !engine::face_fit_precompute(fi, fit, error)) return fail("infer", error);
  Json scan_json;
  if (a.has("--scan")) {
    engine::Image picture = sketch;
    if (!infer_scan_sketch(fi, picture, sketch, scan_json, error) || !check_plausible())
      return fail("infer", a.positional[0] + ": " + error, kExitBadInput);
  }
  engine::FaceInferResult r;
  engine::FaceInferStages stages;
  geom::SketchLines snapped;
  if (!engine::face_infer_staged(fi, sketch, true, r, stages, &snapped, error))
    return fail("infer", a.positional[0] + ": " + error, kExitBadInput);
  Json fit_json;
  if (fit_face && !infer_fit_face(fi, fit, sketch, r, fit_json, error))
    return fail("infer", a.positional[0] + ": " + error, kExitBadInput);
  const Eigen::MatrixXd& V = r.V;
  const engine::FaceModel& model = fi.model;
  // The picture first: when it fails, no mesh is left behind.
  engine::Image picture;
  if (!pic.empty() && (!engine::face_infer_picture(fi, sketch, r, picture, error) ||
                       !engine::write_image(pic, picture, error)))
    return fail("infer", error);
  if (!engine::write_face_mesh(out, V, model.F, error)) return fail("infer", error);
  if (a.has("--json")) {
    Json j = {{"out", out}};
    if (!scan_json.is_null()) j["scan"] = scan_json;
    if (!fit_json.is_null()) j["fit"] = fit_json;
    j["networks"] = two_pass ? "pixel_cnn -> shape code -> pixel_shape_cnn" : "pixel_cnn";
    j["shape_fit_rms_px"] = json_fixed(r.shape_fit_rms_px, 3);
    j["sketch_distance_px"] = {{"face", json_fixed(r.sketch_px, 3)}, {"template", json_fixed(r.template_px, 3)}};
    j.update(infer_details_json(sketch, r, stages, snapped));
    print_json(j);
  } else {
    std::printf("wrote %s (%s%s); its curve handles lie %.2f px from the sketch's lines (the template face's: %.2f)\n",
                out.c_str(), two_pass ? "PixelCNN, then PixelShapeCNN with its shape code" : "PixelCNN",
                !fit_face ? ""
                : fit_json.contains("outline") && fit_json["outline"].value("read_as", "") == "jaw"
                    ? ", fitted to the drawing, its outline read as the jaw"
                    : ", fitted to the drawing",
                r.sketch_px, r.template_px);
  }
  return 0;
}

}  // namespace s2f::cli
