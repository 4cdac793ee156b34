// sketch2face db build | linear | sample | gallery | floor | front-floor
#include <unistd.h>

#include <cstdio>
#include <string>

#include "engine/face_model.h"
#include "engine/offline/db_build.h"
#include "engine/offline/db_views.h"
#include "engine/offline/face_floor.h"
#include "engine/offline/face_front_floor.h"
#include "engine/model_folder.h"
#include "ui/cli/args.h"
#include "ui/cli/commands.h"
#include "ui/cli/json_out.h"

namespace s2f::cli {

namespace {

const char kBuildHelp[] =
    "usage: sketch2face db build [--ict DIR] [--out DIR] [--recompute-modes [--r-id A] [--r-ex B]] [--threads N] [--json]\n"
    "  Builds the 15,000-mesh face database from the ICT Face Model, the bilinear\n"
    "  model (core rebuilt from the committed weights/face_modes.txt) and its error\n"
    "  figures into the model folder.\n"
    "  --ict DIR          ICT-FaceKit data (default: $ICT_FACEKIT_DIR, then ../shared/ict-facekit)\n"
    "  --out DIR          model folder (default: $SKETCH2FACE_MODEL, then build/model); --model too\n"
    "  --recompute-modes  run the N-mode SVD and rewrite the mode matrices (developers)\n"
    "  --modes FILE       mode matrices file (default: weights/face_modes.txt)\n"
    "  --core-check FILE  core fingerprint (default: weights/face_core_check.txt)\n"
    "  --shape-modes FILE shape-code mode matrices (default: weights/shape_modes.txt)\n"
    "  --r-id A --r-ex B  with --recompute-modes: identity and expression mode counts\n"
    "                     (default 50 and 16; `db floor` measures what they cost)\n"
    "  --json             print one JSON object with the figures\n";

const char kLinearHelp[] =
    "usage: sketch2face db linear [--ict DIR] [--out DIR]\n"
    "  Writes only linear_model.bin and jaw.txt into the model folder: ICT's linear\n"
    "  face space on the template, which infer's fit to the drawing moves in, and the\n"
    "  jaw contour, its second reading of a drawn outline (`db build` writes both;\n"
    "  this adds them to a folder built before they existed).\n";

const char kSampleHelp[] =
    "usage: sketch2face db sample --identity I --expression E --level L -o face.obj|.ply [--model DIR] [--json]\n"
    "       sketch2face db sample --interpolated K -o face.obj|.ply\n"
    "  Writes one database mesh (template vertex order). I: 0..149, E: 0..24 or a name\n"
    "  (see --list), L: exaggeration level 1..4 (1 = original). --interpolated K writes\n"
    "  extra face K (0..9999) of the random u-v interpolations, through the bilinear model.\n";

int db_linear(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 2, {"--ict", "--out", "--model"}, {"--help", "-h"}, a, error, 0))
    return fail("db linear", error, 2);
  if (a.has("--help") || a.has("-h")) return std::printf("%s", kLinearHelp), 0;
  const std::string dir = engine::model_folder(a.get("--out", a.get("--model")));
  if (!engine::db_build_linear(a.get("--ict"), dir, error)) return fail("db linear", error);
  std::printf("wrote %s/linear_model.bin and %s/jaw.txt\n", dir.c_str(), dir.c_str());
  return 0;
}

int db_build(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 2,
                  {"--ict", "--out", "--model", "--threads", "--modes", "--core-check", "--shape-modes", "--r-id", "--r-ex"},
                  {"--json", "--recompute-modes", "--help", "-h"}, a, error, 0))
    return fail("db build", error, 2);
  if (a.has("--help") || a.has("-h")) return std::printf("%s", kBuildHelp), 0;
  engine::BuildOptions o;
  o.ict_dir = a.get("--ict");
  o.model_dir = engine::model_folder(a.get("--out", a.get("--model")));
  o.modes_path = a.get("--modes", engine::default_modes_path());
  o.check_path = a.get("--core-check", engine::default_core_check_path());
  o.handles_path = engine::default_handles_path();
  o.shape_modes_path = a.get("--shape-modes", engine::default_shape_modes_path());
  o.recompute_modes = a.has("--recompute-modes");
  long threads = 2, r_id = o.r_id, r_ex = o.r_ex;
  if (a.values.count("--threads") && !parse_int("--threads", a.get("--threads"), threads, error, 1, 64))
    return fail("db build", error, kExitUsage);
  if ((a.values.count("--r-id") || a.values.count("--r-ex")) && !o.recompute_modes)
    return fail("db build", "--r-id and --r-ex go with --recompute-modes (else the modes file decides)", kExitUsage);
  if ((a.values.count("--r-id") && !parse_int("--r-id", a.get("--r-id"), r_id, error, 1, 600)) ||
      (a.values.count("--r-ex") && !parse_int("--r-ex", a.get("--r-ex"), r_ex, error, 1, 25)))
    return fail("db build", error, kExitUsage);
  o.r_id = int(r_id), o.r_ex = int(r_ex);
  o.threads = int(threads);
  // The folder must take the files before minutes of work go into them.
  if (!output_folder_writable(o.model_dir, error)) return fail("db build", error);
  if (o.recompute_modes && (!output_writable(o.modes_path, error) || !output_writable(o.check_path, error) ||
                            !output_writable(o.shape_modes_path, error)))
    return fail("db build", error);
  const bool json = a.has("--json");
  engine::BuildReport r;
  std::string last_stage;
  int last_pct = -1;
  // On a terminal one line per stage, redrawn in place; in logs a line per 10%.
  const bool tty = isatty(fileno(stderr));
  auto progress = [&](const char* stage, double f) {
    const int pct = tty ? int(f * 100) : int(f * 10) * 10;
    if (stage == last_stage && pct == last_pct) return;
    if (tty && stage != last_stage && !last_stage.empty()) std::fprintf(stderr, "\n");
    std::fprintf(stderr, tty ? "\r%-24s %3d%%" : "%-24s %3d%%\n", stage, pct);
    last_stage = stage;
    last_pct = pct;
  };
  if (!engine::db_build(o, r, error, progress)) {
    if (tty) std::fprintf(stderr, "\n");
    return fail("db build", error);
  }
  if (tty) std::fprintf(stderr, "\n");
  if (json) {
    print_json({{"meshes", r.n_meshes}, {"interpolated", r.n_interpolated}, {"identities", r.n_rows},
                {"expressions", r.n_expressions}, {"identity_dim", r.r_id}, {"expression_dim", r.r_ex},
                {"seconds", json_fixed(r.seconds_total, 2)}, {"seconds_meshes", json_fixed(r.seconds_meshes, 2)},
                {"seconds_svd", json_fixed(r.seconds_svd, 2)}, {"seconds_core", json_fixed(r.seconds_core, 2)},
                {"seconds_shape", json_fixed(r.seconds_shape, 2)}, {"mean_error_mm", json_fixed(r.mean_error_mm, 4)},
                {"p95_error_mm", json_fixed(r.p95_error_mm, 4)}, {"max_error_mm", json_fixed(r.max_error_mm, 4)},
                {"modes_recomputed", r.modes_recomputed}, {"core_check_error", json_sig(r.core_check_error, 3)},
                {"model", o.model_dir}});
  } else {
    std::printf("built %ld meshes (+%ld interpolated) in %.1f s into %s\n", r.n_meshes,
                r.n_interpolated, r.seconds_total, o.model_dir.c_str());
    std::printf("bilinear model %d x %d (from %d identities x %d expressions)\n", r.r_id, r.r_ex,
                r.n_rows, r.n_expressions);
    std::printf("vertex error: mean %.3f mm, p95 %.3f mm, max %.3f mm\n", r.mean_error_mm,
                r.p95_error_mm, r.max_error_mm);
    std::printf("core vs committed fingerprint: %.3g relative\n", r.core_check_error);
  }
  return 0;
}

int db_sample_interpolated(const Args& a) {
  std::string error;
  long k = 0;
  if (!parse_int("--interpolated", a.get("--interpolated"), k, error, 0, 9999)) return fail("db sample", error, 2);
  if (!a.values.count("-o")) return fail("db sample", "missing -o (see --help)", 2);
  for (const char* other : {"--identity", "--expression", "--level"})
    if (a.values.count(other)) return fail("db sample", std::string(other) + " does not go with --interpolated", 2);
  if (!output_writable(a.get("-o"), error)) return fail("db sample", error);
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  if (!engine::db_interpolated_face(engine::model_folder(a.get("--model")), k, V, F, error))
    return fail("db sample", error, error.rfind("--interpolated", 0) == 0 ? 2 : 1);
  if (!engine::write_face_mesh(a.get("-o"), V, F, error)) return fail("db sample", error);
  if (a.has("--json"))
    print_json({{"output", a.get("-o")}, {"interpolated", k}, {"vertices", long(V.rows())}});
  return 0;
}

int db_sample(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 2, {"--identity", "--expression", "--level", "-o", "--model", "--interpolated"},
                  {"--json", "--list", "--help", "-h"}, a, error, 0))
    return fail("db sample", error, 2);
  if (a.has("--help") || a.has("-h")) return std::printf("%s", kSampleHelp), 0;
  if (a.has("--list")) {
    const auto rec = engine::db_expressions();
    for (size_t e = 0; e < rec.size(); ++e)
      std::printf("%2zu %-18s %s\n", e, rec[e].name.c_str(), rec[e].caricature ? "caricature" : "everyday");
    return 0;
  }
  if (a.values.count("--interpolated")) return db_sample_interpolated(a);
  for (const char* need : {"--identity", "--expression", "--level", "-o"})
    if (!a.values.count(need)) return fail("db sample", std::string("missing ") + need + " (see --help)", 2);
  long identity = 0, level = 0;
  if (!parse_int("--identity", a.get("--identity"), identity, error, 0, 149) ||
      !parse_int("--level", a.get("--level"), level, error, 1, 4))
    return fail("db sample", error, 2);
  const int expression = engine::db_expression_index(a.get("--expression"), error);
  if (expression < 0) return fail("db sample", error, 2);
  if (!output_writable(a.get("-o"), error)) return fail("db sample", error);
  const std::string dir = engine::model_folder(a.get("--model"));
  engine::FaceModel model;
  Eigen::MatrixXd V;
  if (!engine::db_check_pack(dir, error) || !engine::db_read_mesh(dir, int(identity), expression, int(level), V, error))
    return fail("db sample", error);
  if (!engine::face_model_load(dir, model, error)) return fail("db sample", error);
  const std::string out = a.get("-o");
  if (!engine::write_face_mesh(out, V, model.F, error)) return fail("db sample", error);
  if (a.has("--json"))
    print_json({{"output", out}, {"identity", identity}, {"expression", engine::db_expressions()[size_t(expression)].name},
                {"level", level}, {"vertices", long(V.rows())}});
  return 0;
}

const char kGalleryHelp[] =
    "usage: sketch2face db gallery -o gallery.png [--identity I] [--model DIR] [--preview [--ict DIR]]\n"
    "  Renders one identity across expressions (columns) and exaggeration levels (rows).\n"
    "  --preview builds just the identities up to I from the ICT data instead of\n"
    "  reading the model folder (to look at database settings quickly).\n";

int db_gallery(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 2, {"--identity", "-o", "--model", "--ict"}, {"--help", "-h", "--preview"}, a, error, 0))
    return fail("db gallery", error, 2);
  if (a.has("--help") || a.has("-h")) return std::printf("%s", kGalleryHelp), 0;
  if (!a.values.count("-o")) return fail("db gallery", "missing -o (see --help)", 2);
  long identity = 7;
  if (a.values.count("--identity") && !parse_int("--identity", a.get("--identity"), identity, error, 0, 149))
    return fail("db gallery", error, 2);
  if (!output_writable(a.get("-o"), error)) return fail("db gallery", error);
  engine::Image out;
  if (!engine::db_gallery_render(engine::model_folder(a.get("--model")), a.get("--ict"), int(identity), a.has("--preview"),
                                 out, error))
    return fail("db gallery", error);
  if (!engine::write_image(a.get("-o"), out, error)) return fail("db gallery", error);
  return 0;
}

const char kFloorHelp[] =
    "usage: sketch2face db floor [--expressions recipes|blendshapes|both] [--r-id A,B,..] [--r-ex A,B,..]\n"
    "                            [--identities I] [--faces N] [--db-meshes M] [--rounds R] [--ict DIR] [--threads T] [--json]\n"
    "  The bilinear model's floor: builds the model by N-mode SVD of a tensor over the\n"
    "  database's 600 identity rows and an expression axis (recipes: the database's 25,\n"
    "  as shipped; blendshapes: the neutral face and the 53 ICT blendshapes one at a time;\n"
    "  both: the 25 recipes and the 53 blendshapes), then fits the best codes (vertex loss,\n"
    "  R alternating rounds, default 8) to N faces of the new-face split (default 1000)\n"
    "  and M database meshes (default 500), for every pair of mode counts (default 50\n"
    "  and 16). Prints the mean vertex distance in ICT mm over ICT vertices 0..9408.\n"
    "  --identities I builds the tensor from the database's first I identities only\n"
    "  (default all 150; fewer for quick trials).\n";

int db_floor(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 2, {"--expressions", "--r-id", "--r-ex", "--identities", "--faces", "--db-meshes", "--rounds", "--ict",
                                  "--threads"},
                  {"--json", "--help", "-h"}, a, error, 0))
    return fail("db floor", error, 2);
  if (a.has("--help") || a.has("-h")) return std::printf("%s", kFloorHelp), 0;
  engine::FloorOptions o;
  o.ict_dir = a.get("--ict");
  o.handles_path = engine::default_handles_path();
  if (!engine::parse_floor_expressions(a.get("--expressions", "recipes"), o.expressions))
    return fail("db floor", "--expressions takes recipes, blendshapes or both", 2);
  long identities = o.identities, faces = o.new_faces, db = o.db_meshes, rounds = o.rounds, threads = o.threads;
  if ((a.values.count("--r-id") && !parse_int_list("--r-id", a.get("--r-id"), o.r_id, error, 1, 600)) ||
      (a.values.count("--r-ex") && !parse_int_list("--r-ex", a.get("--r-ex"), o.r_ex, error, 1, 78)) ||
      (a.values.count("--identities") && !parse_int("--identities", a.get("--identities"), identities, error, 1, 150)) ||
      (a.values.count("--faces") && !parse_int("--faces", a.get("--faces"), faces, error, 1, 100000)) ||
      (a.values.count("--db-meshes") && !parse_int("--db-meshes", a.get("--db-meshes"), db, error, 0, 15000)) ||
      (a.values.count("--rounds") && !parse_int("--rounds", a.get("--rounds"), rounds, error, 1, 100)) ||
      (a.values.count("--threads") && !parse_int("--threads", a.get("--threads"), threads, error, 1, 64)))
    return fail("db floor", error, 2);
  o.identities = int(identities), o.new_faces = int(faces), o.db_meshes = int(db), o.rounds = int(rounds), o.threads = int(threads);
  engine::FloorReport r;
  auto progress = [](const std::string& s) { std::fprintf(stderr, "%s\n", s.c_str()); };
  if (!engine::face_floor(o, r, error, progress)) return fail("db floor", error, r.bad_options ? kExitUsage : 1);
  if (a.has("--json")) {
    Json rows = Json::array();
    for (const engine::FloorRow& x : r.rows)
      rows.push_back(Json{{"r_id", x.r_id}, {"r_ex", x.r_ex}, {"new_mm", json_fixed(x.new_mm, 4)},
                      {"new_p95_mm", json_fixed(x.new_p95_mm, 4)}, {"db_mm", json_fixed(x.db_mm, 4)},
                      {"core_mb", json_fixed(x.core_mb, 1)}});
    print_json({{"expressions", engine::floor_expressions_name(o.expressions)}, {"identities", r.identities},
                {"expression_axis", r.expressions}, {"new_faces", o.new_faces}, {"db_meshes", o.db_meshes},
                {"rounds", o.rounds}, {"seconds", json_fixed(r.seconds_total, 1)}, {"rows", rows}});
    return 0;
  }
  std::printf("tensor: %d identity rows x %d expressions (%s); %d new faces, %d database meshes, %d rounds\n",
              r.identities, r.expressions, engine::floor_expressions_name(o.expressions), o.new_faces, o.db_meshes,
              o.rounds);
  std::printf("%5s %5s %12s %12s %12s %9s\n", "r_id", "r_ex", "new ICT mm", "new p95", "db ICT mm", "core MB");
  for (const engine::FloorRow& x : r.rows)
    std::printf("%5d %5d %12.3f %12.3f %12.3f %9.1f\n", x.r_id, x.r_ex, x.new_mm, x.new_p95_mm, x.db_mm, x.core_mb);
  return 0;
}

const char kFrontFloorHelp[] =
    "usage: sketch2face db front-floor [--faces N | --set faces.json] [--noise-px A,B,..] [--blendshape-sd S]\n"
    "                                  [--leave-out CURVE,CURVE] [--ict DIR] [--threads T] [--json]\n"
    "  What a front view can tell: how near the best reader of an exact front-view\n"
    "  drawing could come to the 3D face. For N faces of the new-face split (default\n"
    "  1000; --set: a face set's faces, as `eval --drawings` reads), the reader is given the pose and sees, with Gaussian noise of each\n"
    "  sigma in canvas px (default 0.25,0.5,1,2,4; 9 px per ICT cm), the curve handles'\n"
    "  positions across their curves (curves), their x and y (handles), or x and y of\n"
    "  every face vertex (all), with the expression given or not (prior N(0, S^2) on\n"
    "  each blendshape weight, default S 0.3); it answers with the posterior mean of\n"
    "  ICT's linear face under ICT's prior. Prints ICT mm over vertices 0..9408: all\n"
    "  faces (and their plane and depth parts), the faces in ICT's space (identity\n"
    "  N(0, 1), no exaggeration; with the expression given, no reader of those numbers\n"
    "  can be nearer in RMS), and ICT's mean face for scale. --leave-out: handle curves\n"
    "  not seen (curves, handles), e.g. ear_left,ear_right for drawings without ears.\n";

int db_front_floor(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 2, {"--faces", "--set", "--noise-px", "--blendshape-sd", "--leave-out", "--ict", "--threads"},
                  {"--json", "--help", "-h"}, a, error, 0))
    return fail("db front-floor", error, 2);
  if (a.has("--help") || a.has("-h")) return std::printf("%s", kFrontFloorHelp), 0;
  engine::FrontFloorOptions o;
  o.ict_dir = a.get("--ict");
  o.handles_path = engine::default_handles_path();
  o.faces_json = a.get("--set");
  o.leave_out = split_list(a.get("--leave-out"));
  if (!o.faces_json.empty() && a.values.count("--faces")) return fail("db front-floor", "--faces and --set exclude each other", 2);
  long faces = o.faces, threads = o.threads;
  if ((a.values.count("--faces") && !parse_int("--faces", a.get("--faces"), faces, error, 1, 100000)) ||
      (a.values.count("--noise-px") && !parse_float_list("--noise-px", a.get("--noise-px"), o.noise_px, error)) ||
      (a.values.count("--blendshape-sd") && !parse_float("--blendshape-sd", a.get("--blendshape-sd"), o.blendshape_sd, error)) ||
      (a.values.count("--threads") && !parse_int("--threads", a.get("--threads"), threads, error, 1, 64)))
    return fail("db front-floor", error, 2);
  o.faces = int(faces), o.threads = int(threads);
  engine::FrontFloorReport r;
  auto progress = [](const std::string& s) { std::fprintf(stderr, "%s\n", s.c_str()); };
  if (!engine::face_front_floor(o, r, error, progress))
    return fail("db front-floor", error, r.bad_options ? kExitUsage : error.rfind(o.faces_json, 0) == 0 && !o.faces_json.empty() ? kExitBadInput : 1);
  if (a.has("--json")) {
    Json rows = Json::array();
    for (const engine::FrontFloorRow& x : r.rows)
      rows.push_back(Json{{"seen", engine::front_seen_name(x.seen)}, {"expression_given", x.expression_given},
                          {"noise_px", x.noise_px}, {"mm", json_fixed(x.mm, 4)}, {"plane_mm", json_fixed(x.plane_mm, 4)},
                          {"depth_mm", json_fixed(x.depth_mm, 4)}, {"in_space_mm", json_fixed(x.in_space_mm, 4)},
                          {"in_space_rms_mm", json_fixed(x.in_space_rms_mm, 4)}});
    print_json({{"faces", r.faces}, {"in_space", r.in_space},
                {"observations", Json{{"curves", r.observations[0]}, {"handles", r.observations[1]},
                                      {"all", r.observations[2]}}},
                {"blendshape_sd", o.blendshape_sd}, {"leave_out", o.leave_out}, {"mean_face_mm", json_fixed(r.mean_face_mm, 4)},
                {"mean_face_in_space_mm", json_fixed(r.mean_face_in_space_mm, 4)},
                {"seconds", json_fixed(r.seconds, 1)}, {"rows", rows}});
    return 0;
  }
  std::printf("%d %s faces (%d in ICT's space); numbers seen per face: curves %d, handles %d, all %d\n", r.faces,
              o.faces_json.empty() ? "new" : o.faces_json.c_str(),
              r.in_space, r.observations[0], r.observations[1], r.observations[2]);
  std::printf("ICT's mean face: %.3f ICT mm (in ICT's space %.3f)\n", r.mean_face_mm, r.mean_face_in_space_mm);
  std::printf("%-8s %-10s %8s %9s %9s %9s %11s %11s\n", "seen", "expression", "noise px", "ICT mm", "plane", "depth",
              "in space", "its RMS");
  for (const engine::FrontFloorRow& x : r.rows)
    std::printf("%-8s %-10s %8.2f %9.3f %9.3f %9.3f %11.3f %11.3f\n", engine::front_seen_name(x.seen),
                x.expression_given ? "given" : "read", x.noise_px, x.mm, x.plane_mm, x.depth_mm, x.in_space_mm,
                x.in_space_rms_mm);
  return 0;
}

}  // namespace

int cmd_db(int argc, char** argv) {
  const std::string sub = argc > 1 ? argv[1] : "";
  if (sub == "build") return db_build(argc, argv);
  if (sub == "linear") return db_linear(argc, argv);
  if (sub == "sample") return db_sample(argc, argv);
  if (sub == "gallery") return db_gallery(argc, argv);
  if (sub == "floor") return db_floor(argc, argv);
  if (sub == "front-floor") return db_front_floor(argc, argv);
  if (sub == "--help" || sub == "-h")
    return std::printf("%s\n%s\n%s\n%s\n%s\n%s", kBuildHelp, kLinearHelp, kSampleHelp, kGalleryHelp, kFloorHelp,
                       kFrontFloorHelp),
           0;
  return fail("db", sub.empty() ? "missing subcommand: build, linear, sample, gallery, floor or front-floor (see --help)"
                                : "unknown subcommand '" + sub + "' (build, linear, sample, gallery, floor or front-floor)", 2);
}

}  // namespace s2f::cli
