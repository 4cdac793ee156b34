// sketch2face gesture: train, evaluate and run the pen-gesture classifier
// (paper 6.2, docs/gestures.md).
#include <cstdio>
#include <string>

#include "engine/model_folder.h"
#include "engine/gesture_classifier.h"
#include "engine/gesture_reading.h"
#include "engine/pictures.h"
#include "engine/offline/gesture_independent.h"
#include "engine/offline/gesture_train.h"
#include "ui/cli/args.h"
#include "ui/cli/commands.h"

namespace s2f::cli {

namespace {

const char kHelp[] =
    "usage: sketch2face gesture GESTURE.png|STROKES.json [--weights FILE] [--json]\n"
    "       sketch2face gesture train [--out FILE] [--seed S] [--data-seed D] [--epochs N]\n"
    "                                 [--lr R] [--threads T] [--max-steps N] [--json]\n"
    "       sketch2face gesture eval [--weights FILE] [--independent FILE] [--validation FILE]\n"
    "                                [--threads T] [--json]\n"
    "  Classifies one pen stroke into the ten gestures (line, region, left/right arrow,\n"
    "  up/down roll 1-3) with the gesture CNN; below the confidence threshold stored in\n"
    "  the weights it prints \"none\" (not a gesture: no edit). GESTURE.png is a 256x256\n"
    "  image, dark lines on white; STROKES.json is {\"points\": [[x, y], ...]} in canvas\n"
    "  pixels. `train` trains on generated strokes (15,000 images: 14,000 train, 1,000\n"
    "  held out) with the project's trainer, checkpointing to FILE.ckpt and resuming from\n"
    "  it; --max-steps stops early (resume later with the same command). `eval` reports\n"
    "  held-out and unseen-style accuracy, the confusion matrix, the threshold and its\n"
    "  false-trigger rate on non-gesture strokes, the accuracy and confusion on the\n"
    "  independent set (--independent, default tests/data/gestures_independent.json;\n"
    "  \"\" for none) and on the validation set (--validation, default\n"
    "  tests/data/gestures_validation.json), and the classification time (picture, CNN and the stroke's\n"
    "  geometric reading). A PNG is cropped to its ink and centred as strokes are.\n"
    "  Weights default to weights/gesture_cnn.s2fw of the checkout.\n";

std::string default_weights() { return engine::weights_folder() + "/gesture_cnn.s2fw"; }

bool ends_with(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

int run_train(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 2,
                  {"--out", "--seed", "--data-seed", "--epochs", "--lr", "--threads", "--max-steps", "--checkpoint"},
                  {"--json", "--help"}, a, error, 0))
    return fail("gesture train", error, 2);
  if (a.has("--help")) return std::printf("%s", kHelp), 0;
  engine::GestureTrainOptions o;
  o.out = a.get("--out", default_weights());
  o.checkpoint = a.get("--checkpoint");
  long v;
  double f;
  if (a.values.count("--seed")) {
    if (!parse_int("--seed", a.get("--seed"), v, error, 0, 1L << 40)) return fail("gesture train", error, 2);
    o.seed = uint64_t(v);
  }
  if (a.values.count("--data-seed")) {
    if (!parse_int("--data-seed", a.get("--data-seed"), v, error, 0, 1L << 40)) return fail("gesture train", error, 2);
    o.data_seed = uint64_t(v);
  }
  if (a.values.count("--epochs")) {
    if (!parse_int("--epochs", a.get("--epochs"), v, error, 1, 1000)) return fail("gesture train", error, 2);
    o.epochs = int(v);
  }
  if (a.values.count("--threads")) {
    if (!parse_int("--threads", a.get("--threads"), v, error, 1, 64)) return fail("gesture train", error, 2);
    o.threads = int(v);
  }
  if (a.values.count("--max-steps")) {
    if (!parse_int("--max-steps", a.get("--max-steps"), v, error, 0, 2147483647L)) return fail("gesture train", error, 2);
    o.max_steps = int(v);
  }
  if (a.values.count("--lr")) {
    if (!parse_float("--lr", a.get("--lr"), f, error) || !(f > 0 && f < 10)) return fail("gesture train", error.empty() ? "--lr must be in (0, 10)" : error, 2);
    o.lr = float(f);
  }
  o.command = "sketch2face gesture train --seed " + std::to_string(o.seed) + " --data-seed " +
              std::to_string(o.data_seed) + " --epochs " + std::to_string(o.epochs) + " --lr " + a.get("--lr", "0.01");
  const bool json = a.has("--json");
  if (!output_writable(o.out, error)) return fail("gesture train", error);
  o.progress = [](const std::string& line, bool final) {
    std::fprintf(stderr, final ? "\r%s\033[K\n" : "\r%s\033[K", line.c_str());
    std::fflush(stderr);
  };
  engine::GestureTrainReport r;
  if (!engine::gesture_train(o, r, error)) return fail("gesture train", error);
  if (json)
    std::printf("{\"finished\": %s, \"steps\": %lld, \"seconds\": %.1f, \"loss\": %.5f, \"out\": \"%s\"}\n",
                r.finished ? "true" : "false", (long long)r.steps, r.seconds, r.last_loss, o.out.c_str());
  return 0;
}

// An outside set's JSON member: "NAME": {accuracy, counts, confusion with "none" last}.
void print_outside_json(const char* name, const engine::GestureOutsideEval& e) {
  const int K = engine::kGestureClasses;
  std::printf(", \"%s\": {\"gestures\": %d, \"accuracy\": %.4f, \"none\": %d, \"false_trigger_rate\": %.4f, "
              "\"confusion\": [", name, e.gestures, e.accuracy, e.none, e.false_trigger);
  for (int i = 0; i <= K; ++i) {
    std::printf("%s[", i ? ", " : "");
    for (int j = 0; j <= K; ++j) std::printf("%s%d", j ? ", " : "", e.confusion[i][j]);
    std::printf("]");
  }
  std::printf("]}");
}

void print_outside_text(const char* name, const engine::GestureOutsideEval& e) {
  if (e.gestures + e.none == 0) return;
  const int K = engine::kGestureClasses;
  std::printf("%s set: %.2f%% of %d gestures right (accepted, right class); false triggers %.2f%% of %d non-gestures\n",
              name, 100 * e.accuracy, e.gestures, 100 * e.false_trigger, e.none);
  std::printf("confusion (%s; rows true, columns predicted, last none):\n", name);
  for (int i = 0; i <= K; ++i) {
    std::printf("  %-12s", i < K ? engine::gesture_name(engine::Gesture(i)) : "none");
    for (int j = 0; j <= K; ++j) std::printf(" %4d", e.confusion[i][j]);
    std::printf("\n");
  }
}

void print_matrix(const int (*m)[engine::kGestureClasses]) {
  std::printf("[");
  for (int i = 0; i < engine::kGestureClasses; ++i) {
    std::printf("%s[", i ? ", " : "");
    for (int j = 0; j < engine::kGestureClasses; ++j) std::printf("%s%d", j ? ", " : "", m[i][j]);
    std::printf("]");
  }
  std::printf("]");
}

int run_eval(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 2, {"--weights", "--threads", "--independent", "--validation"}, {"--json", "--help"}, a, error, 0))
    return fail("gesture eval", error, 2);
  if (a.has("--help")) return std::printf("%s", kHelp), 0;
  long threads = 2;
  if (a.values.count("--threads") && !parse_int("--threads", a.get("--threads"), threads, error, 1, 64))
    return fail("gesture eval", error, 2);
  const std::string w = a.get("--weights", default_weights());
  engine::GestureEval ev;
  const std::string ind = a.values.count("--independent") ? a.get("--independent") : engine::gesture_independent_default_path();
  const std::string val = a.values.count("--validation") ? a.get("--validation") : engine::gesture_validation_default_path();
  if (!engine::gesture_evaluate(w, int(threads), ev, error, ind, val)) return fail("gesture eval", error);
  if (a.has("--json")) {
    std::printf("{\"weights\": \"%s\", \"held_out_accuracy\": %.4f, \"held_out\": %d, \"unseen_style_accuracy\": %.4f, "
                "\"unseen\": %d, \"threshold\": %.4f, \"false_trigger_rate\": %.4f, \"non_gesture\": %d, "
                "\"false_trigger_rate_wander\": %.4f, \"wander\": %d, \"held_out_rejected\": %.4f, \"unseen_rejected\": %.4f, \"ms_mean\": %.3f, \"ms_median\": %.3f, "
                "\"ms_max\": %.3f, \"kind_threshold\": %.4f, \"clear_kind_threshold\": %.4f, \"classes\": [",
                w.c_str(), ev.held_out_accuracy, ev.held_out, ev.unseen_accuracy, ev.unseen, ev.threshold,
                ev.false_trigger, ev.non_gesture, ev.false_trigger_wander, ev.wander, ev.held_out_rejected, ev.unseen_rejected, ev.ms_mean, ev.ms_median,
                ev.ms_max, ev.kind_threshold, ev.clear_kind_threshold);
    for (int i = 0; i < engine::kGestureClasses; ++i) std::printf("%s\"%s\"", i ? ", " : "", engine::gesture_name(engine::Gesture(i)));
    std::printf("], \"confusion_held_out\": ");
    print_matrix(ev.confusion);
    std::printf(", \"confusion_unseen\": ");
    print_matrix(ev.confusion_unseen);
    print_outside_json("independent", ev.independent);
    print_outside_json("validation", ev.validation);
    std::printf("}\n");
    return 0;
  }
  std::printf("held-out accuracy    %.2f%% (%d images)\n", 100 * ev.held_out_accuracy, ev.held_out);
  std::printf("unseen-style accuracy %.2f%% (%d images)\n", 100 * ev.unseen_accuracy, ev.unseen);
  std::printf("threshold %.3f: false triggers %.2f%% of %d non-gesture strokes; refuses %.2f%% held-out, %.2f%% unseen\n",
              ev.threshold, 100 * ev.false_trigger, ev.non_gesture, 100 * ev.held_out_rejected, 100 * ev.unseen_rejected);
  std::printf("wandering scribbles: false triggers %.2f%% of %d\n", 100 * ev.false_trigger_wander, ev.wander);
  std::printf("classification %.3f ms mean, %.3f median, %.3f max\n", ev.ms_mean, ev.ms_median, ev.ms_max);
  print_outside_text("independent", ev.independent);
  print_outside_text("validation", ev.validation);
  std::printf("kind threshold %.3f, %.3f with a clear reading (line, region, arrow, roll: the CNN with the stroke's reading)\n",
              ev.kind_threshold, ev.clear_kind_threshold);
  std::printf("confusion (held out; rows true, columns predicted):\n");
  for (int i = 0; i < engine::kGestureClasses; ++i) {
    std::printf("  %-12s", engine::gesture_name(engine::Gesture(i)));
    for (int j = 0; j < engine::kGestureClasses; ++j) std::printf(" %4d", ev.confusion[i][j]);
    std::printf("\n");
  }
  return 0;
}

}  // namespace

int cmd_gesture(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "train") return run_train(argc, argv);
  if (argc >= 2 && std::string(argv[1]) == "eval") return run_eval(argc, argv);
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 1, {"--weights"}, {"--json", "--help"}, a, error, 1)) return fail("gesture", error, 2);
  if (a.has("--help")) return std::printf("%s", kHelp), 0;
  if (a.positional.size() != 1) return fail("gesture", "give one GESTURE.png or STROKES.json (see --help)", 2);
  const std::string in = a.positional[0];
  engine::GestureClassifier c;
  if (!engine::gesture_classifier_load(a.get("--weights", default_weights()), c, error)) return fail("gesture", error);
  engine::GestureResult r;
  engine::GestureReading g;  // a picture has none (valid false)
  if (ends_with(in, ".json")) {
    Eigen::MatrixX2d stroke;
    if (!engine::gesture_read_stroke_json(in, stroke, error) || !engine::gesture_classify_stroke(c, stroke, r, error))
      return fail("gesture", error, kExitBadInput);
    g = engine::gesture_read(stroke);
  } else {
    engine::Image img;
    if (!engine::read_image(in, 1, img, error) || !engine::gesture_classify_image(c, img, r, error))
      return fail("gesture", error, kExitBadInput);
  }
  const char* name = r.cls >= 0 ? engine::gesture_name(engine::Gesture(r.cls)) : "none";
  if (a.has("--json")) {
    std::printf("{\"class\": \"%s\", \"best\": \"%s\", \"confidence\": %.4f, \"threshold\": %.4f, \"kind_threshold\": %.4f, "
                "\"clear_kind_threshold\": %.4f, \"clear_reading\": %s, \"ms\": %.3f, \"probabilities\": {",
                name, engine::gesture_name(engine::Gesture(r.best)), r.confidence, c.threshold, c.kind_threshold,
                c.clear_kind_threshold, r.clear ? "true" : "false", r.ms);
    for (int i = 0; i < engine::kGestureClasses; ++i) std::printf("%s\"%s\": %.4f", i ? ", " : "", engine::gesture_name(engine::Gesture(i)), r.probs[i]);
    std::printf("}");
    if (g.valid)
      std::printf(", \"reading\": {\"extent\": %.1f, \"straightness\": %.3f, \"closure\": %.3f, \"turning\": %.3f, "
                  "\"loops\": %d, \"side\": %d, \"apex_side\": %d, \"apex_depth\": %.3f, "
                  "\"apex_gap\": %.3f}",
                  g.extent, g.straightness, g.closure, g.turning, g.loops, g.side, g.apex_side, g.apex_depth, g.apex_gap);
    std::printf("}\n");
  } else {
    std::printf("%s (kind confidence %.3f, kind threshold %.3f, %.2f ms)\n", name, r.confidence, c.kind_threshold, r.ms);
  }
  return 0;
}

}  // namespace s2f::cli
