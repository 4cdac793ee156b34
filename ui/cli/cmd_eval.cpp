// sketch2face eval: the paper's ablation table (7.3) on the held-out models.
#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <tuple>
#include <sys/stat.h>

#include "engine/offline/face_eval.h"
#include "engine/offline/face_eval_fit.h"
#include "engine/offline/face_train.h"
#include "engine/model_folder.h"
#include "engine/pictures.h"
#include "ui/cli/args.h"
#include "ui/cli/commands.h"
#include "ui/cli/json_out.h"
#include "engine/offline/plot_curves.h"

namespace s2f::cli {

namespace {

const char kHelp[] =
    "usage: sketch2face eval [--weights A.s2fw,B.s2fw,...] [--model DIR] [--limit N] [--clean]\n"
    "                        [--no-mmfit] [--targets] [--fit] [--error-maps DIR] [--threads T] [--json]\n"
    "                        [--split new|grid|both] [--new-faces N] [--snapped | --exact]\n"
    "  Two splits, the new-face split first: N faces (default 1000) drawn afresh from\n"
    "  the ICT model by a stream no training face comes from (new identities, a quarter\n"
    "  of them strong; expressions as new mixtures of up to 3 blendshapes; needs the\n"
    "  ICT data), then the grid split: the held-out 10% of the 25,000 database models\n"
    "  (identities and expressions seen in training with other partners).\n"
    "  Mean vertex error (mm), meshes scaled\n"
    "  so the face is 200 mm tall (face height: the vertical extent of the template's\n"
    "  silhouette handle), over all template vertices and over the face region\n"
    "  (vertices inside the front-view silhouette, in front of its mean depth).\n"
    "  One test sketch per model, augmented like the training sketches (--clean: not\n"
    "  augmented), from a seed training never uses. Weights default to the five\n"
    "  networks in weights/ (PixelShapeCNN, PixelCNN, PixelCNN-Wrinkle, ShapeNN,\n"
    "  PixelCNNSingle); MMfitting fits u, v to the x, y of the test meshes' handle\n"
    "  vertices; mean_face is the ICT neutral for every model. \"ICT face\" is real ICT\n"
    "  mm over ICT vertices 0..9408 (face, ears, front of the neck).\n"
    "  --targets adds the test models' own target codes (the error the\n"
    "  truncated bilinear model cannot avoid). --limit scores the first N test\n"
    "  models only. --error-maps writes a per-vertex error picture per network\n"
    "  (colour bar 0 to 8 mm). --fit adds the faces `infer` makes (PixelCNN, the\n"
    "  shape code snapped from the drawing, PixelShapeCNN: row infer) and the same\n"
    "  fitted to the drawing (row infer+fit, `infer --fit`), on one thread.\n"
    "  Each network reads the shape input it was trained on (face.shape_labels in\n"
    "  its file): the exact labels of each test sketch's curves, or, for a network\n"
    "  trained with --snapped-from, the input infer's first round makes of the\n"
    "  sketch (weights/pixel_cnn.s2fw's curves snapped onto its ink). --snapped:\n"
    "  every network reads the snapped input; --exact: every one the exact labels.\n"
    "       sketch2face eval --drawings [DIR] [--styles A,B] [--json]: infer on drawings of new\n"
    "  faces made outside the project, per style (see eval --drawings --help).\n"
    "       sketch2face eval --probes [--json]: linear probes of the shape inputs (see\n"
    "  eval --probes --help).\n";

// One row of the table: the errors (mm, 4 decimals) and the time per model (ms).
Json eval_result_json(const engine::FaceEvalResult& r) {
  return {{"net", r.name}, {"shape_input", r.shape_input}, {"shape_labels", r.shape_labels}, {"mean_mm", json_fixed(r.mean_mm, 4)}, {"face_mm", json_fixed(r.face_mm, 4)},
          {"ict_face_mm", json_fixed(r.ict_face_mm, 4)}, {"median_model_mm", json_fixed(r.median_model_mm, 4)},
          {"p95_model_mm", json_fixed(r.p95_model_mm, 4)}, {"ms", json_fixed(r.ms_mean, 3)}};
}

bool exists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

}  // namespace

int cmd_eval(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--drawings") return cmd_eval_drawings(argc, argv);
    else if (std::string(argv[i]) == "--probes") return cmd_eval_probes(argc, argv);
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 1, {"--weights", "--model", "--limit", "--error-maps", "--threads", "--split", "--new-faces"},
                  {"--clean", "--no-mmfit", "--targets", "--fit", "--snapped", "--exact", "--json", "--help"}, a, error, 0))
    return fail("eval", error, 2);
  if (a.has("--help")) return std::printf("%s", kHelp), 0;
  if (a.has("--snapped") && a.has("--exact")) return fail("eval", "--snapped and --exact exclude each other", 2);
  long limit = 0, threads = 2;
  if (a.values.count("--limit") && !parse_int("--limit", a.get("--limit"), limit, error, 1, 1000000))
    return fail("eval", error, 2);
  if (a.values.count("--threads") && !parse_int("--threads", a.get("--threads"), threads, error, 1, 64))
    return fail("eval", error, 2);
  const std::string maps_dir = a.get("--error-maps");
  if (!maps_dir.empty() && !output_writable(maps_dir + "/error_check.png", error))
    return fail("eval", "--error-maps: " + error);
  std::vector<std::string> paths;
  if (a.values.count("--weights")) {
    paths = split_list(a.get("--weights"));
    paths.erase(std::remove(paths.begin(), paths.end(), std::string()), paths.end());
    if (paths.empty()) return fail("eval", "--weights names no file", 2);
  } else {
    for (const char* n : engine::kFaceVariants) {
      const std::string p = engine::weights_folder() + "/" + n + ".s2fw";
      if (exists(p)) paths.push_back(p);
      else std::fprintf(stderr, "eval: %s not found, skipped\n", p.c_str());
    }
  }
  std::vector<engine::FaceRegressor> nets(paths.size());
  for (size_t i = 0; i < paths.size(); ++i)
    if (!engine::face_regressor_load(paths[i], 1, nets[i], error)) return fail("eval", error);
  uint64_t data_seed = nets.empty() ? 1 : uint64_t(nets[0].data_seed);
  for (const auto& n : nets)
    if (uint64_t(n.data_seed) != data_seed) return fail("eval", n.path + " was trained on another split (data seed)", 2);
  if (nets.empty() && a.has("--no-mmfit")) return fail("eval", "nothing to evaluate", 2);

  const std::string split = a.get("--split", "both");
  if (split != "both" && split != "new" && split != "grid") return fail("eval", "--split must be new, grid or both", 2);
  long new_faces = 1000;
  if (a.values.count("--new-faces") && !parse_int("--new-faces", a.get("--new-faces"), new_faces, error, 1, 100000))
    return fail("eval", error, 2);
  engine::FaceDataOptions dopt;
  dopt.model_dir = engine::model_folder(a.get("--model"));
  dopt.seed = data_seed;
  dopt.threads = int(threads);
  dopt.new_faces = split == "grid" ? 0 : int(new_faces);
  engine::FaceData d;
  if (!engine::face_data_load(dopt, d, error)) return fail("eval", error);

  engine::FaceInfer fi;  // --fit: the run-time path
  engine::FaceFit fit;
  if (a.has("--fit")) {
    const std::string w = engine::weights_folder() + "/";
    if (!engine::face_infer_load(dopt.model_dir, w + "pixel_cnn.s2fw", w + "pixel_shape_cnn.s2fw", fi, error) ||
        !engine::face_fit_precompute(fi, fit, error))
      return fail("eval", error);
    if (uint64_t(fi.full.data_seed) != data_seed) return fail("eval", "--fit: the shipped networks were trained on another split", 2);
  }
  struct SplitResults {
    std::string name;
    std::vector<int> models;
    std::vector<engine::FaceEvalResult> results;
  };
  std::vector<SplitResults> splits;
  if (split != "grid") splits.push_back({"new_faces", d.test_new, {}});
  if (split != "new") splits.push_back({"grid", d.test, {}});
  for (SplitResults& sp : splits) {
    std::vector<int>& models = sp.models;
    if (limit > 0 && size_t(limit) < models.size()) models.resize(size_t(limit));
    std::map<std::tuple<bool, bool, bool>, engine::SketchSet> sets;  // by (wrinkles, curve samples, snapped)
    for (auto& n : nets) {
      const bool snapped = n.shape() && !a.has("--exact") && (a.has("--snapped") || n.snapped_labels);
      const auto key = std::make_tuple(n.wrinkles, n.shape_samples, snapped);
      const bool have = sets.count(key) > 0;
      engine::SketchSet& set = sets[key];
      if (!have) {
        engine::SketchSetOptions so;
        so.wrinkles = n.wrinkles;
        so.shape_samples = n.shape_samples;
        so.augment = !a.has("--clean");
        so.seed = engine::face_test_seed(data_seed);
        so.threads = int(threads);
        if (!engine::sketch_set_make(d, models, so, set, error)) return fail("eval", error);
        if (snapped &&  // the shape inputs infer's first round makes, not the exact labels
            !engine::sketch_set_snap(d, dopt.model_dir, engine::weights_folder() + "/pixel_cnn.s2fw", int(threads), set,
                                     error))
          return fail("eval", error);
      }
      engine::FaceEvalResult r;
      if (!engine::face_evaluate(d, n, set, int(threads), r, error)) return fail("eval", error);
      sp.results.push_back(r);
    }
    if (a.has("--fit")) {  // infer's faces, then fitted to the drawing
      engine::SketchSet own;
      engine::SketchSetOptions so;
      so.wrinkles = fi.full.wrinkles;
      so.augment = !a.has("--clean");
      so.seed = engine::face_test_seed(data_seed);
      so.threads = int(threads);
      if (!engine::sketch_set_make(d, models, so, own, error)) return fail("eval", error);
      engine::FaceEvalResult plain, fitted;
      if (!engine::face_evaluate_infer(d, fi, &fit, own, plain, fitted, error)) return fail("eval", error);
      sp.results.push_back(plain);
      sp.results.push_back(fitted);
    }
    if (!a.has("--no-mmfit")) {
      engine::FaceEvalResult r;
      engine::face_evaluate_mmfit(d, models, int(threads), r);
      sp.results.push_back(r);
    }
    engine::FaceEvalResult mean;
    engine::face_score_mean_face(d, models, int(threads), mean);
    sp.results.push_back(mean);
    if (a.has("--targets")) {  // the floor: codes a perfect network would output
      Eigen::MatrixXf U(models.size(), d.U.cols()), W(models.size(), d.W.cols());
      for (size_t i = 0; i < models.size(); ++i) U.row(Eigen::Index(i)) = d.U.row(models[i]), W.row(Eigen::Index(i)) = d.W.row(models[i]);
      engine::FaceEvalResult r;
      engine::face_score_codes(d, models, U, W, int(threads), r);
      r.name = "target_codes";
      sp.results.push_back(r);
    }
  }
  const std::string maps = a.get("--error-maps");
  if (!maps.empty())
    for (const auto& r : splits.back().results)  // the grid split's (the paper's table)
    {
      engine::Image img = engine::face_error_map(d, r.vertex_mm, 8.0);
      for (int mm = 0; mm <= 8; mm += 2)  // colour bar ticks (mm), bar spans x 10 .. width - 11
        engine::draw_text(img, 10 + (img.width - 21) * mm / 8 - (mm == 8 ? 6 : 0), img.height - 12, std::to_string(mm), 2);
      if (!engine::write_image(maps + "/error_" + r.name + ".png", img, error)) return fail("eval", error);
    }
  if (a.has("--json")) {
    Json js = Json::array();
    for (const SplitResults& sp : splits) {
      Json results = Json::array();
      for (const auto& r : sp.results) results.push_back(eval_result_json(r));
      js.push_back({{"split", sp.name}, {"test_models", sp.models.size()}, {"results", results}});
    }
    print_json({{"augmented", !a.has("--clean")}, {"face_height_cm", json_fixed(d.metric.face_height_cm, 3)},
                {"mm_per_cm", json_fixed(d.metric.mm_per_unit, 4)}, {"face_region_vertices", d.metric.region_count},
                {"splits", js}});
    return 0;
  }
  for (const SplitResults& sp : splits) {
    std::printf("%s split: %zu test models, %s sketches; face height %.2f cm -> 200 mm\n", sp.name.c_str(),
                sp.models.size(), a.has("--clean") ? "clean" : "augmented", d.metric.face_height_cm);
    std::printf("%-24s %10s %10s %10s %10s %10s %8s\n", "network", "all (mm)", "face (mm)", "ICT face", "median", "p95",
                "ms");
    for (const auto& r : sp.results)
      std::printf("%-24s %10.3f %10.3f %10.3f %10.3f %10.3f %8.3f\n",
                  (r.name + (r.shape_labels == "snapped" ? " (snapped)" : "")).c_str(), r.mean_mm, r.face_mm,
                  r.ict_face_mm, r.median_model_mm, r.p95_model_mm, r.ms_mean);
  }
  return 0;
}

}  // namespace s2f::cli
