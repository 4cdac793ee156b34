// sketch2face eval --probes: linear probes of the shape inputs (engine/offline/face_probes.h).
#include <cstdio>
#include <string>

#include "engine/model_folder.h"
#include "engine/offline/face_probes.h"
#include "ui/cli/args.h"
#include "ui/cli/commands.h"
#include "ui/cli/json_out.h"

namespace s2f::cli {

namespace {

const char kHelp[] =
    "usage: sketch2face eval --probes [--fresh F] [--new-faces N] [--model DIR] [--threads T] [--json]\n"
    "  How much of a new face each shape input holds: a ridge regression from the\n"
    "  input to the whole mesh, fitted on F fresh training faces (default 4000; the\n"
    "  training stream of data seed 1) and scored on the first N faces of the\n"
    "  new-face split (default 1000), mean vertex error as `eval` reports it. Inputs:\n"
    "  the exact x, y of the curve-handle vertices (and with 0.5 mm of noise), the\n"
    "  labelled curves' samples and the 66-number shape code, each from render's\n"
    "  clean and augmented lines (training draws: 2 per face, with drawing\n"
    "  conventions). A few minutes on two threads; needs the ICT data.\n";

}  // namespace

int cmd_eval_probes(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 1, {"--fresh", "--new-faces", "--model", "--threads"}, {"--probes", "--json", "--help"}, a,
                  error, 0))
    return fail("eval", error, 2);
  if (a.has("--help")) return std::printf("%s", kHelp), 0;
  long fresh = 4000, new_faces = 1000, threads = 2;
  if ((a.values.count("--fresh") && !parse_int("--fresh", a.get("--fresh"), fresh, error, 10, 100000)) ||
      (a.values.count("--new-faces") && !parse_int("--new-faces", a.get("--new-faces"), new_faces, error, 1, 100000)) ||
      (a.values.count("--threads") && !parse_int("--threads", a.get("--threads"), threads, error, 1, 64)))
    return fail("eval", error, 2);
  engine::FaceDataOptions dopt;
  dopt.model_dir = engine::model_folder(a.get("--model"));
  dopt.threads = int(threads);
  dopt.cache_interpolated = false;
  dopt.train_interpolated = false;
  dopt.fresh_train = int(fresh);
  dopt.new_faces = int(new_faces);
  engine::FaceData d;
  if (!engine::face_data_load(dopt, d, error)) return fail("eval", error);
  engine::FaceProbeOptions po;
  po.threads = int(threads);
  std::vector<engine::FaceProbe> probes;
  if (!engine::face_probes(d, po, probes, error)) return fail("eval", error);
  if (a.has("--json")) {
    Json rows = Json::array();
    for (const engine::FaceProbe& p : probes)
      rows.push_back({{"input", p.input}, {"lines", p.lines}, {"features", p.features},
                      {"mean_mm", json_fixed(p.result.mean_mm, 4)}, {"face_mm", json_fixed(p.result.face_mm, 4)},
                      {"ict_face_mm", json_fixed(p.result.ict_face_mm, 4)}});
    print_json({{"fresh_train", fresh}, {"new_faces", d.test_new.size()}, {"probes", rows}});
    return 0;
  }
  std::printf("linear probes: %ld fresh training faces, %zu new faces\n", fresh, d.test_new.size());
  std::printf("%-14s %-12s %8s %10s %10s %10s\n", "input", "lines", "numbers", "all (mm)", "face (mm)", "ICT face");
  for (const engine::FaceProbe& p : probes)
    std::printf("%-14s %-12s %8d %10.3f %10.3f %10.3f\n", p.input.c_str(), p.lines.c_str(), p.features,
                p.result.mean_mm, p.result.face_mm, p.result.ict_face_mm);
  return 0;
}

}  // namespace s2f::cli
