// sketch2face train: trains a face regression network (paper 4.4) in the
// paper's three steps, resumable from its checkpoints.
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>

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
    "usage: sketch2face train [--net NAME] [--out FILE] [--model DIR] [--seed S] [--data-seed D]\n"
    "                         [--sketches K] [--epochs E1,E2,E3] [--lr R1,R2,R3] [--threads T]\n"
    "                         [--head-epochs H] [--head-lr R] [--clip C] [--handle-weight W]\n"
    "                         [--clip-per-tensor] [--adam] [--max-steps N] [--fresh F] [--no-interpolated]\n"
    "                         [--conventions [--jaw-outline P] [--extra-lines P] [--rule-ears P]] [--curve-samples]\n"
    "                         [--snapped-from PIXEL.s2fw] [--json]\n"
    "  Trains NAME (pixel_shape_cnn, the default and shipped network; pixel_cnn,\n"
    "  pixel_cnn_wrinkle, shape_nn, pixel_cnn_single for the ablation table) on the\n"
    "  25,000 database models of the model folder, 10% held out by --data-seed.\n"
    "  Step 1 classifies the 600 identity rows and 25 expressions, step 2 regresses\n"
    "  u and v with the convolutions frozen, step 3 minimises the vertex loss (curve\n"
    "  handle vertices weighted W, default 5) over all layers; E1,E2,E3 epochs each\n"
    "  (default 2,2,8), K augmented sketches per model rendered once (default 3).\n"
    "  --head-epochs H starts step 3 with H epochs of the fully connected layers\n"
    "  alone (convolutions still frozen, their features computed once; rate R,\n"
    "  default 0.01). Step 2 always trains on such cached features. Gradients are\n"
    "  clipped to a global norm of C (default 5; 0: no clipping); --clip-per-tensor\n"
    "  clips each of the T trainable tensors to C / sqrt(T) instead. --adam runs step 3's\n"
    "  all-layer epochs with Adam (decoupled weight decay) at R3 instead of SGD.\n"
    "  Checkpoints go to FILE.ckpt.step1, .step2, .step3h, .step3; a rerun resumes;\n"
    "  --max-steps stops early. The training curve is appended to FILE.log.csv.\n"
    "  --limit-models N trains on the first N training models only (quick trials).\n"
    "  --fresh F adds F faces drawn afresh from the ICT model (new identities, blendshape\n"
    "  mixtures, continuous exaggeration) to the training set, and the end-of-epoch\n"
    "  curve scores the new-face split; --no-interpolated leaves the database's\n"
    "  interpolated faces out of training. Both need the ICT data (ICT_FACEKIT_DIR).\n"
    "  --conventions draws the training sketches with varied drawing conventions\n"
    "  (docs/training.md; `render --augment --conventions` shows them); --jaw-outline P\n"
    "  draws a share P (0..1) of them with the jaw inside the silhouette as the outline,\n"
    "  closed by a hairline, the silhouette and ears left out of the labels (needs --fresh);\n"
    "  --extra-lines P draws each of pupils, double brows and nasolabial folds, lines no\n"
    "  curve handle describes, with probability P (0..1) into the pictures; --rule-ears P\n"
    "  draws a share P of them with the ears where the common rule for drawing heads puts\n"
    "  them (brows to nose base; ICT's project lower), the ears left out of the labels.\n"
    "  --curve-samples: the shape input is the labelled curves' samples (2 per point,\n"
    "  40 on the silhouette, 8 on each feature line) instead of the 66-number code.\n"
    "  --snapped-from: the shape input of each training sketch as infer's first round\n"
    "  makes it (this PixelCNN's curves snapped onto the sketch), not the exact labels.\n"
    "  FILE defaults to weights/NAME.s2fw of the checkout.\n"
    "       sketch2face train plot LOG.csv [LOG2.csv ...] -o CURVES.png\n"
    "  Draws training logs: a row per log, a panel per step, loss (log scale; blue)\n"
    "  against the batch, the end-of-epoch test RMS squared (mm^2; red dots).\n";

// "a,b,c" into three numbers.
bool parse_triple(const std::string& name, const std::string& text, double out[3], std::string& error) {
  std::stringstream ss(text);
  std::string part;
  int n = 0;
  while (std::getline(ss, part, ',')) {
    if (n == 3 || !parse_float(name, part, out[n], error)) {
      if (error.empty()) error = name + " takes three comma-separated numbers";
      return false;
    }
    ++n;
  }
  if (n != 3) error = name + " takes three comma-separated numbers";
  return n == 3;
}

int run_plot(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 2, {"-o"}, {"--help"}, a, error)) return fail("train plot", error, 2);
  if (a.has("--help")) return std::printf("%s", kHelp), 0;
  if (a.positional.empty() || a.get("-o").empty()) return fail("train plot", "give logs and -o CURVES.png", 2);
  if (!output_writable(a.get("-o"), error)) return fail("train plot", error);
  std::vector<engine::CurveLog> logs(a.positional.size());
  for (size_t i = 0; i < logs.size(); ++i)
    if (!engine::read_curve_log(a.positional[i], logs[i], error)) return fail("train plot", error, kExitBadInput);
  if (!engine::write_image(a.get("-o"), engine::plot_curves(logs), error)) return fail("train plot", error);
  return 0;
}

}  // namespace

int cmd_train(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "plot") return run_plot(argc, argv);
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 1,
                  {"--net", "--out", "--model", "--seed", "--data-seed", "--sketches", "--epochs", "--lr", "--threads",
                   "--handle-weight", "--max-steps", "--limit-models", "--head-epochs", "--head-lr", "--clip",
                   "--fresh", "--snapped-from", "--jaw-outline", "--extra-lines", "--rule-ears"},
                  {"--clip-per-tensor", "--adam", "--no-interpolated", "--conventions", "--curve-samples", "--json", "--help"}, a, error))
    return fail("train", error, 2);
  if (a.has("--help")) return std::printf("%s", kHelp), 0;
  if (!a.positional.empty()) return fail("train", "unexpected argument '" + a.positional[0] + "'", 2);
  engine::FaceTrainOptions o;
  o.variant = a.get("--net", "pixel_shape_cnn");
  engine::FaceVariant var;
  if (!engine::face_variant(o.variant, var, error)) return fail("train", error, 2);
  o.out = a.get("--out", engine::weights_folder() + "/" + o.variant + ".s2fw");
  o.model_dir = engine::model_folder(a.get("--model"));
  long v;
  auto int_opt = [&](const char* name, long lo, long hi, long& out) {
    if (!a.values.count(name)) return true;
    if (!parse_int(name, a.get(name), v, error, lo, hi)) return false;
    out = v;
    return true;
  };
  // A number option in (lo, hi) or [lo, hi] (`closed_lo`), `message` when it is not.
  auto float_opt = [&](const char* name, double lo, bool closed_lo, double hi, const char* message, double& out) {
    if (!a.values.count(name)) return true;
    double x;
    if (!parse_float(name, a.get(name), x, error) || !(closed_lo ? x >= lo : x > lo) || !(x <= hi) ||
        (!closed_lo && !(x < hi))) {
      if (error.empty()) error = message;
      return false;
    }
    out = x;
    return true;
  };
  long limit_models = 0;
  if (!int_opt("--limit-models", 1, 1L << 30, limit_models)) return fail("train", error, 2);
  o.limit_models = int(limit_models);
  long fresh = 0;
  if (!int_opt("--fresh", 0, 200000, fresh)) return fail("train", error, 2);
  o.fresh_faces = int(fresh);
  o.train_interpolated = !a.has("--no-interpolated");
  o.conventions = a.has("--conventions");
  o.shape_samples = a.has("--curve-samples");
  o.snapped_from = a.get("--snapped-from");
  long seed = 1, data_seed = 1, sketches = o.sketch_variants, threads = o.threads, max_steps = -1;
  if (!int_opt("--seed", 0, 1L << 40, seed) || !int_opt("--data-seed", 0, 1L << 40, data_seed) ||
      !int_opt("--sketches", 1, 32, sketches) || !int_opt("--threads", 1, 64, threads) ||
      !int_opt("--max-steps", 0, 1L << 40, max_steps))
    return fail("train", error, 2);
  o.seed = uint64_t(seed), o.data_seed = uint64_t(data_seed);
  o.sketch_variants = int(sketches), o.threads = int(threads), o.max_steps = max_steps;
  double e3[3], l3[3];
  if (a.values.count("--epochs")) {
    if (!parse_triple("--epochs", a.get("--epochs"), e3, error)) return fail("train", error, 2);
    for (int i = 0; i < 3; ++i) {
      if (!(e3[i] >= 0 && e3[i] <= 1000) || e3[i] != int(e3[i])) return fail("train", "--epochs must be whole numbers 0..1000", 2);
      o.epochs[i] = int(e3[i]);
    }
  }
  if (a.values.count("--lr")) {
    if (!parse_triple("--lr", a.get("--lr"), l3, error)) return fail("train", error, 2);
    for (int i = 0; i < 3; ++i) {
      if (!(l3[i] > 0 && l3[i] < 10)) return fail("train", "--lr rates must be in (0, 10)", 2);
      o.lr[i] = float(l3[i]);
    }
  }
  long head = 0;
  if (!int_opt("--head-epochs", 0, 1000, head)) return fail("train", error, 2);
  o.head_epochs = int(head);
  double head_lr = o.head_lr;
  if (!float_opt("--head-lr", 0, false, 10, "--head-lr must be in (0, 10)", head_lr) ||
      !float_opt("--clip", 0, true, 1e6, "--clip must be 0 (none) .. 1e6", o.clip) ||
      !float_opt("--handle-weight", 1, true, 100, "--handle-weight must be 1..100", o.handle_weight) ||
      !float_opt("--jaw-outline", 0, true, 1, "--jaw-outline must be 0..1", o.jaw_outline) ||
      !float_opt("--extra-lines", 0, true, 1, "--extra-lines must be 0..1", o.extra_lines) ||
      !float_opt("--rule-ears", 0, true, 1, "--rule-ears must be 0..1", o.rule_ears))
    return fail("train", error, 2);
  if (o.extra_lines > 0 && !o.conventions) return fail("train", "--extra-lines goes with --conventions", 2);
  if (o.rule_ears > 0 && !o.conventions) return fail("train", "--rule-ears goes with --conventions", 2);
  if (o.jaw_outline > 0 && (!o.conventions || o.fresh_faces == 0))
    return fail("train", "--jaw-outline goes with --conventions and --fresh (it needs the ICT landmarks)", 2);
  o.head_lr = float(head_lr);
  o.clip_per_tensor = a.has("--clip-per-tensor");
  o.adam = a.has("--adam");
  if (!output_writable(o.out, error) || !output_writable(o.out + ".ckpt.step1", error) ||
      !output_writable(o.out + ".log.csv", error))
    return fail("train", error);
  char jaw_arg[40] = "";
  if (o.jaw_outline > 0) std::snprintf(jaw_arg, sizeof jaw_arg, " --jaw-outline %g", o.jaw_outline);
  char extra_arg[80] = "";
  if (o.extra_lines > 0) std::snprintf(extra_arg, sizeof extra_arg, " --extra-lines %g", o.extra_lines);
  if (o.rule_ears > 0)
    std::snprintf(extra_arg + std::strlen(extra_arg), sizeof extra_arg - std::strlen(extra_arg), " --rule-ears %g", o.rule_ears);
  char cmd[1024];
  std::snprintf(cmd, sizeof cmd, "sketch2face train --net %s --seed %llu --data-seed %llu --sketches %d --epochs %d,%d,%d --lr %g,%g,%g "
                "--head-epochs %d --head-lr %g --clip %g%s%s --handle-weight %g%s%s%s%s%s%s%s",
                o.variant.c_str(), (unsigned long long)o.seed, (unsigned long long)o.data_seed, o.sketch_variants,
                o.epochs[0], o.epochs[1], o.epochs[2], o.lr[0], o.lr[1], o.lr[2], o.head_epochs, o.head_lr, o.clip, o.clip_per_tensor ? " --clip-per-tensor" : "", o.adam ? " --adam" : "", o.handle_weight,
                o.fresh_faces > 0 ? (" --fresh " + std::to_string(o.fresh_faces)).c_str() : "",
                o.train_interpolated ? "" : " --no-interpolated", o.conventions ? " --conventions" : "",
                jaw_arg, extra_arg,
                o.shape_samples ? " --curve-samples" : "",
                o.snapped_from.empty() ? "" : (" --snapped-from " + o.snapped_from).c_str());
  o.command = cmd;
  o.progress = [](const std::string& line, bool final) {
    std::fprintf(stderr, final ? "\r%s\033[K\n" : "\r%s\033[K", line.c_str());
    std::fflush(stderr);
  };
  engine::FaceTrainReport r;
  if (!engine::face_train(o, r, error)) return fail("train", error);
  if (a.has("--json"))
    print_json({{"net", o.variant}, {"finished", r.finished}, {"steps", (long long)r.steps},
                {"seconds", json_fixed(r.seconds, 1)}, {"seconds_data", json_fixed(r.seconds_data, 1)},
                {"val_rms_mm", json_fixed(r.val_rms_mm, 4)}, {"out", o.out}});
  return 0;
}

}  // namespace s2f::cli
