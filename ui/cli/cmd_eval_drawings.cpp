// sketch2face eval --drawings: the product path on drawings of new faces made
// outside the project, per drawing style (docs/independent_faces.md).
#include <cstdio>
#include <string>
#include <vector>

#include "engine/offline/face_drawings_eval.h"
#include "ui/cli/args.h"
#include "ui/cli/commands.h"
#include "ui/cli/json_out.h"

namespace s2f::cli {

namespace {

const char kHelp[] =
    "usage: sketch2face eval --drawings [DIR] [--styles A,B,...] [--model DIR] [--ict DIR]\n"
    "                        [--pixel A.s2fw] [--full B.s2fw] [--one-line-mouth] [--threads T] [--json]\n"
    "  DIR (default tests/data/faces_independent) holds faces.json (sketch2face faces\n"
    "  sample) and a folder per drawing style with <face id>.png for every face.\n"
    "  Each drawing goes through infer's path (PixelCNN, snapped shape code,\n"
    "  PixelShapeCNN, the fit to the drawing; weights/pixel_cnn.s2fw and\n"
    "  pixel_shape_cnn.s2fw by default; rows --no-fit: the face before the fit)\n"
    "  and is compared with the face's true mesh, rebuilt from its ICT weights:\n"
    "  mean vertex distance in eval millimetres (face 200 mm tall; all template\n"
    "  vertices and the face region, as eval reports) and in ICT millimetres over\n"
    "  vertices 0-9408 (face, ears, front of the neck), ordinary and strong\n"
    "  identities apart. Beside it: the mean face (ICT neutral) and the bilinear\n"
    "  model's floor (u, v fitted to the true mesh). lines px: infer's face's curves\n"
    "  to the drawing (symmetric); truth px: how far the drawing's ink lies from the\n"
    "  true face's curves (mean over the true curves' pixels; what the drawing gets\n"
    "  wrong before any reader). --one-line-mouth: the fit closes an open mouth onto a\n"
    "  mouth drawn as one line, as the app's does (engine/face_fit.h).\n";

void print_row(const char* name, int n, const engine::MeshError& all, const engine::MeshError& ord,
               const engine::MeshError& strong, double px, double truth_px) {
  std::printf("%-20s %5d %9.3f %9.3f %9.3f %9.3f %9.3f", name, n, all.mm, all.face_mm, ord.ict_mm, strong.ict_mm,
              all.ict_mm);
  if (px >= 0) std::printf(" %9.2f %9.2f", px, truth_px);
  std::printf("\n");
}

Json error_json(const engine::MeshError& e) {
  return {{"mm", json_fixed(e.mm, 4)}, {"face_mm", json_fixed(e.face_mm, 4)}, {"ict_mm", json_fixed(e.ict_mm, 4)},
          {"ict_plane_mm", json_fixed(e.ict_plane_mm, 4)}, {"ict_depth_mm", json_fixed(e.ict_depth_mm, 4)}};
}

// "all", "ordinary", "strong": the mean errors of row `which` over those faces.
Json groups_json(const engine::DrawingsEval& ev, int which, bool no_fit = false) {
  return {{"all", error_json(engine::drawings_mean(ev, which, -1, nullptr, no_fit))},
          {"ordinary", error_json(engine::drawings_mean(ev, which, 0, nullptr, no_fit))},
          {"strong", error_json(engine::drawings_mean(ev, which, 1, nullptr, no_fit))}};
}

// One style: its groups, the same before the fit, the lines' distance and each face's ICT mm.
Json style_json(const engine::DrawingsEval& ev, size_t s) {
  Json j = {{"style", ev.styles[s]}};
  j.update(groups_json(ev, int(s)));
  j["no_fit"] = groups_json(ev, int(s), true);
  j["sketch_px"] = json_fixed(engine::drawings_mean_sketch_px(ev, int(s)), 3);
  j["truth_px"] = json_fixed(engine::drawings_mean_truth_px(ev, int(s)), 3);
  Json by_curve = Json::object();
  const std::vector<double> px = engine::drawings_mean_truth_px_by_curve(ev, int(s));
  for (size_t c = 0; c < px.size() && c < size_t(geom::kCurveCount); ++c)
    if (px[c] >= 0) by_curve[geom::kCurveNames[c]] = json_fixed(px[c], 3);
  j["truth_px_by_curve"] = by_curve;
  Json per_face = Json::array();
  for (const auto& f : ev.faces) per_face.push_back(json_fixed(f.infer[s].ict_mm, 3));
  j["per_face_ict_mm"] = per_face;
  return j;
}

}  // namespace

int cmd_eval_drawings(int argc, char** argv) {
  // `--drawings` with no folder after it means the committed set.
  std::vector<std::string> words(argv, argv + argc);
  for (size_t i = 0; i < words.size(); ++i)
    if (words[i] == "--drawings" && (i + 1 == words.size() || words[i + 1].rfind("--", 0) == 0))
      words.insert(words.begin() + long(i) + 1, engine::face_set_independent_dir());
  std::vector<char*> av;
  for (std::string& w : words) av.push_back(&w[0]);
  Args a;
  std::string error;
  if (!parse_args(int(av.size()), av.data(), 1,
                  {"--drawings", "--styles", "--model", "--ict", "--pixel", "--full", "--threads"},
                  {"--json", "--one-line-mouth", "--help"}, a, error, 0))
    return fail("eval", error, kExitUsage);
  if (a.has("--help")) return std::printf("%s", kHelp), 0;
  engine::DrawingsEvalOptions o;
  long threads = 2;
  if (a.values.count("--threads") && !parse_int("--threads", a.get("--threads"), threads, error, 1, 64))
    return fail("eval", error, kExitUsage);
  o.dir = a.get("--drawings"), o.model_dir = a.get("--model"), o.ict_dir = a.get("--ict");
  o.pixel_path = a.get("--pixel"), o.full_path = a.get("--full"), o.threads = int(threads);
  o.styles = split_list(a.get("--styles"));
  o.fit.one_line_mouth = a.has("--one-line-mouth");
  engine::DrawingsEval ev;
  if (!engine::drawings_evaluate(o, ev, error))  // the set's own faults are bad input; the model's, a failure
    return fail("eval", error, exit_for(error, {o.dir}));
  int n_ord = 0, n_strong = 0;
  engine::drawings_mean(ev, engine::kMeanFace, 0, &n_ord);
  engine::drawings_mean(ev, engine::kMeanFace, 1, &n_strong);
  if (a.has("--json")) {
    Json styles = Json::array();
    for (size_t s = 0; s < ev.styles.size(); ++s) styles.push_back(style_json(ev, s));
    print_json({{"drawings", ev.dir}, {"faces", ev.faces.size()}, {"ordinary", n_ord}, {"strong", n_strong},
                {"face_height_cm", json_fixed(ev.metric.face_height_cm, 3)},
                {"mm_per_cm", json_fixed(ev.metric.mm_per_unit, 4)}, {"face_region_vertices", ev.metric.region_count},
                {"ict_front_vertices", engine::kIctFrontVertices},
                {"landmark_check_px", json_fixed(ev.landmark_check_px, 4)}, {"styles", styles},
                {"mean_face", groups_json(ev, engine::kMeanFace)}, {"bilinear_floor", groups_json(ev, engine::kFloor)}});
    return 0;
  }
  std::printf("%s: %zu faces (%d ordinary, %d strong); eval mm: face %.2f cm -> 200 mm; ICT mm over vertices 0-%d\n",
              ev.dir.c_str(), ev.faces.size(), n_ord, n_strong, ev.metric.face_height_cm,
              engine::kIctFrontVertices - 1);
  std::printf("%-20s %5s %9s %9s %9s %9s %9s %9s %9s\n", "style", "faces", "all mm", "face mm", "ICT ord", "ICT strong",
              "ICT all", "lines px", "truth px");
  for (size_t s = 0; s < ev.styles.size(); ++s) {
    print_row(("infer: " + ev.styles[s]).c_str(), int(ev.faces.size()), engine::drawings_mean(ev, int(s), -1),
              engine::drawings_mean(ev, int(s), 0), engine::drawings_mean(ev, int(s), 1),
              engine::drawings_mean_sketch_px(ev, int(s)), engine::drawings_mean_truth_px(ev, int(s)));
    print_row(("  --no-fit: " + ev.styles[s]).c_str(), int(ev.faces.size()),
              engine::drawings_mean(ev, int(s), -1, nullptr, true), engine::drawings_mean(ev, int(s), 0, nullptr, true),
              engine::drawings_mean(ev, int(s), 1, nullptr, true), -1, -1);
  }
  for (int w : {engine::kMeanFace, engine::kFloor})
    print_row(w == engine::kMeanFace ? "mean face" : "bilinear floor", int(ev.faces.size()),
              engine::drawings_mean(ev, w, -1), engine::drawings_mean(ev, w, 0), engine::drawings_mean(ev, w, 1), -1, -1);
  return 0;
}

}  // namespace s2f::cli
