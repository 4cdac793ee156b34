// sketch2face gesture: train, evaluate and run the pen-gesture classifier
// (paper 6.2, docs/gestures.md).
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/model_folder.h"
#include "engine/gesture_classifier.h"
#include "engine/gesture_reading.h"
#include "engine/pictures.h"
#include "engine/offline/gesture_independent.h"
#include "engine/offline/gesture_train.h"
#include "ui/cli/args.h"
#include "ui/cli/commands.h"
#include "ui/cli/json_out.h"

namespace s2f::cli {

namespace {

const char kHelp[] =
    "usage: sketch2face gesture GESTURE.png|STROKES.json [--weights FILE] [--json]\n"
    "       sketch2face gesture train [--out FILE] [--seed S] [--data-seed D] [--epochs N]\n"
    "                                 [--lr R] [--threads T] [--max-steps N] [--checkpoint F] [--json]\n"
    "       sketch2face gesture eval [--weights FILE] [--independent FILE] [--validation FILE]\n"
    "                                [--recorded FILE] [--threads T] [--json]\n"
    "  Classifies one pen stroke into the ten gestures (line, region, left/right arrow,\n"
    "  up/down roll 1-3) with the gesture CNN; below the confidence threshold stored in\n"
    "  the weights it prints \"none\" (not a gesture: no edit). GESTURE.png is a 256x256\n"
    "  image, dark lines on white; STROKES.json is {\"points\": [[x, y], ...]} in canvas\n"
    "  pixels. `train` trains on generated strokes (15,000 images: 14,000 train, 1,000\n"
    "  held out) with the project's trainer, checkpointing to FILE.ckpt (or --checkpoint F)\n"
    "  and resuming from it; --max-steps stops early (resume later with the same command). `eval` reports\n"
    "  held-out and unseen-style accuracy, the confusion matrix, the threshold and its\n"
    "  false-trigger rate on non-gesture strokes, the accuracy and confusion on the\n"
    "  independent set (--independent, default tests/data/gestures_independent.json;\n"
    "  \"\" for none) and on the validation set (--validation, default\n"
    "  tests/data/gestures_validation.json), on the strokes drawn in the app's window (--recorded,\n"
    "  default tests/data/gestures_app.json), and the classification time (picture, CNN and the stroke's\n"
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
    print_json({{"finished", r.finished}, {"steps", r.steps}, {"seconds", r.seconds}, {"loss", r.last_loss},
                {"out", o.out}});
  return 0;
}

// An outside set as JSON: accuracy, counts, confusion with "none" last.
nlohmann::ordered_json outside_json(const engine::GestureOutsideEval& e) {
  const int K = engine::kGestureClasses;
  nlohmann::ordered_json m = nlohmann::ordered_json::array();
  for (int i = 0; i <= K; ++i) m.push_back(std::vector<int>(e.confusion[i], e.confusion[i] + K + 1));
  return {{"gestures", e.gestures}, {"accuracy", e.accuracy}, {"none", e.none},
          {"false_trigger_rate", e.false_trigger}, {"confusion", m}};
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

nlohmann::ordered_json matrix_json(const int (*m)[engine::kGestureClasses]) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (int i = 0; i < engine::kGestureClasses; ++i)
    out.push_back(std::vector<int>(m[i], m[i] + engine::kGestureClasses));
  return out;
}

int run_eval(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 2, {"--weights", "--threads", "--independent", "--validation", "--recorded"}, {"--json", "--help"},
                  a, error, 0))
    return fail("gesture eval", error, 2);
  if (a.has("--help")) return std::printf("%s", kHelp), 0;
  long threads = 2;
  if (a.values.count("--threads") && !parse_int("--threads", a.get("--threads"), threads, error, 1, 64))
    return fail("gesture eval", error, 2);
  const std::string w = a.get("--weights", default_weights());
  engine::GestureEval ev;
  const std::string ind = a.values.count("--independent") ? a.get("--independent") : engine::gesture_independent_default_path();
  const std::string val = a.values.count("--validation") ? a.get("--validation") : engine::gesture_validation_default_path();
  const std::string rec = a.values.count("--recorded") ? a.get("--recorded") : engine::gesture_recorded_default_path();
  if (!engine::gesture_evaluate(w, int(threads), ev, error, ind, val, rec)) return fail("gesture eval", error);
  if (a.has("--json")) {
    nlohmann::ordered_json j = {{"weights", w}, {"held_out_accuracy", ev.held_out_accuracy}, {"held_out", ev.held_out},
                        {"unseen_style_accuracy", ev.unseen_accuracy}, {"unseen", ev.unseen},
                        {"threshold", ev.threshold}, {"false_trigger_rate", ev.false_trigger},
                        {"non_gesture", ev.non_gesture}, {"false_trigger_rate_wander", ev.false_trigger_wander},
                        {"wander", ev.wander}, {"held_out_rejected", ev.held_out_rejected},
                        {"unseen_rejected", ev.unseen_rejected}, {"ms_mean", ev.ms_mean},
                        {"ms_median", ev.ms_median}, {"ms_max", ev.ms_max}, {"kind_threshold", ev.kind_threshold},
                        {"clear_kind_threshold", ev.clear_kind_threshold}};
    nlohmann::ordered_json classes = nlohmann::ordered_json::array();
    for (int i = 0; i < engine::kGestureClasses; ++i) classes.push_back(engine::gesture_name(engine::Gesture(i)));
    j["classes"] = classes;
    j["confusion_held_out"] = matrix_json(ev.confusion);
    j["confusion_unseen"] = matrix_json(ev.confusion_unseen);
    j["independent"] = outside_json(ev.independent);
    j["validation"] = outside_json(ev.validation);
    j["recorded"] = outside_json(ev.recorded);
    print_json(j);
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
  print_outside_text("recorded", ev.recorded);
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
    auto r4 = [](double x) { return std::round(x * 1e4) / 1e4; };  // the figures' printed precision
    nlohmann::ordered_json j = {{"class", name}, {"best", engine::gesture_name(engine::Gesture(r.best))},
                        {"confidence", r4(r.confidence)}, {"threshold", r4(c.threshold)},
                        {"kind_threshold", r4(c.kind_threshold)}, {"clear_kind_threshold", r4(c.clear_kind_threshold)},
                        {"clear_reading", r.clear}, {"ms", std::round(r.ms * 1e3) / 1e3}};
    nlohmann::ordered_json probs = nlohmann::ordered_json::object();
    for (int i = 0; i < engine::kGestureClasses; ++i) probs[engine::gesture_name(engine::Gesture(i))] = r4(r.probs[i]);
    j["probabilities"] = probs;
    if (g.valid)
      j["reading"] = {{"extent", g.extent}, {"straightness", g.straightness}, {"closure", g.closure},
                      {"turning", g.turning}, {"loops", g.loops}, {"side", g.side}, {"apex_side", g.apex_side},
                      {"apex_depth", g.apex_depth}, {"apex_gap", g.apex_gap}};
    print_json(j);
  } else {
    std::printf("%s (kind confidence %.3f, kind threshold %.3f, %.2f ms)\n", name, r.confidence, c.kind_threshold, r.ms);
  }
  return 0;
}

}  // namespace s2f::cli
