#include "engine/offline/gesture_train.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "engine/gesture_reading.h"
#include "engine/offline/gesture_independent.h"
#include "engine/offline/run_util.h"
#include "base/timer.h"
#include "nn/train/checkpoint.h"
#include "nn/train/loss.h"
#include "nn/train/sgd.h"
#include "nn/train/train_net.h"

namespace s2f::engine {

namespace {



float lr_at(const GestureTrainOptions& o, int64_t step, int64_t total) {
  const double f = double(step) / double(std::max<int64_t>(1, total));
  return o.lr * (f < 0.6 ? 1.0f : f < 0.85 ? 0.1f : 0.01f);
}

// The epoch's order of the training examples (gestures then outliers).
std::vector<int> epoch_order(uint64_t seed, int64_t epoch, int n) {
  std::vector<int> v(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) v[size_t(i)] = i;
  nn::train::TrainRng r(seed * 1000003ull + uint64_t(epoch) + 17);
  for (int i = n - 1; i > 0; --i) std::swap(v[size_t(i)], v[size_t(r.next() % uint64_t(i + 1))]);
  return v;
}

// Top-1 accuracy of the trainer's network on a set (batched forward).
double trainer_accuracy(nn::train::TrainNet& t, const GestureSet& s, ThreadPool* pool) {
  const int B = 50, S = kGestureImage * kGestureImage;
  std::vector<float> img(size_t(B) * S);
  int correct = 0;
  for (int b0 = 0; b0 < s.count(); b0 += B) {
    const int n = std::min(B, s.count() - b0);
    for (int i = 0; i < n; ++i) s.image(b0 + i, img.data() + size_t(i) * S);
    nn::train::train_forward(t, n, img.data(), nullptr, pool);
    for (int i = 0; i < n; ++i) {
      const float* z = t.outputs[0].data() + size_t(i) * kGestureClasses;
      if (int(std::max_element(z, z + kGestureClasses) - z) == s.labels[size_t(b0 + i)]) ++correct;
    }
  }
  return s.count() ? double(correct) / s.count() : 0;
}

// Runs the set through the trainer in batches and calls fn(index, probs) for
// each gesture (gestures true) or each non-gesture (false).
template <class Fn>
void for_each_trainer_output(nn::train::TrainNet& t, const GestureSet& s, bool gestures, ThreadPool* pool, Fn fn) {
  const int B = 50, S = kGestureImage * kGestureImage;
  std::vector<float> img(size_t(B) * S);
  float p[kGestureClasses];
  for (int b0 = 0; b0 < s.count(); b0 += B) {
    const int n = std::min(B, s.count() - b0);
    for (int i = 0; i < n; ++i) s.image(b0 + i, img.data() + size_t(i) * S);
    nn::train::train_forward(t, n, img.data(), nullptr, pool);
    for (int i = 0; i < n; ++i) {
      if ((s.labels[size_t(b0 + i)] >= 0) != gestures) continue;
      nn::train::train_net_output(t, 0, i, p);
      fn(b0 + i, p);
    }
  }
}

// Top probabilities of a set through the trainer (for the threshold).
std::vector<double> trainer_confidence(nn::train::TrainNet& t, const GestureSet& s, bool gestures,
                                       ThreadPool* pool) {
  std::vector<double> v;
  for_each_trainer_output(t, s, gestures, pool,
                          [&](int, const float* p) { v.push_back(*std::max_element(p, p + kGestureClasses)); });
  return v;
}

// Kind probabilities of a set through the trainer, combined with each
// stroke's reading (gesture_reading_combine): what the product path
// compares with the kind thresholds, split by whether the reading is clear.
// A stroke the reading refuses counts 0.
struct KindConfidence {
  std::vector<double> clear, unclear;
};
KindConfidence trainer_kind_confidence(nn::train::TrainNet& t, const GestureSet& s, bool gestures, ThreadPool* pool) {
  KindConfidence v;
  for_each_trainer_output(t, s, gestures, pool, [&](int k, const float* p) {
    GestureResult r;
    std::copy(p, p + kGestureClasses, r.probs);
    const GestureReading g = size_t(k) < s.strokes.size() ? gesture_read(s.strokes[size_t(k)]) : GestureReading{};
    gesture_reading_combine(g, 0.0, r);
    (r.clear ? v.clear : v.unclear).push_back(r.cls >= 0 ? r.confidence : 0.0);
  });
  return v;
}

}  // namespace

double gesture_choose_threshold(const std::vector<double>& g, const std::vector<double>& o, size_t g_total,
                                size_t o_total) {
  // Minimise refused gestures + triggering non-gestures (equal weight per
  // set, i.e. balanced error, each counted against its whole set) over
  // candidate cuts; ties go to the lower cut.
  const size_t gn = std::max(g_total, g.size()), on = std::max(o_total, o.size());
  std::vector<double> cand = {0.0};
  for (double x : o) cand.push_back(std::min(1.0, x + 1e-6));
  double best_t = 0, best_err = 1e30;
  std::sort(cand.begin(), cand.end());
  for (double t : cand) {
    const double rg = double(std::count_if(g.begin(), g.end(), [&](double x) { return x < t; })) / std::max<size_t>(1, gn);
    const double ro = double(std::count_if(o.begin(), o.end(), [&](double x) { return x >= t; })) / std::max<size_t>(1, on);
    const double err = rg + ro;
    if (err < best_err - 1e-12) best_err = err, best_t = t;
  }
  return best_t;
}

bool gesture_train(const GestureTrainOptions& o, GestureTrainReport& report, std::string& error) {
  namespace tr = nn::train;
  if (o.epochs < 1 || o.batch < 1 || !(o.lr > 0) || o.threads < 1) {
    error = "gesture_train: epochs, batch, threads must be >= 1 and lr > 0";
    return false;
  }
  const std::string ckpt = o.checkpoint.empty() ? o.out + ".ckpt" : o.checkpoint;
  auto say = [&](const std::string& s, bool final) {
    if (o.progress) o.progress(s, final);
  };
  const Timer t_data;
  GestureDataOptions dopt;
  dopt.seed = o.data_seed;
  dopt.threads = o.threads;
  GestureData d;
  say("generating gesture data (seed " + std::to_string(o.data_seed) + ")", true);
  if (!gesture_data_make(dopt, d, error)) return false;
  say("data: " + std::to_string(d.train.count()) + " train, " + std::to_string(d.held_out.count()) +
          " held out, " + std::to_string(d.unseen.count()) + " unseen style, " + std::to_string(d.outliers.count()) +
          " non-gesture outliers (" + std::to_string(int(t_data.seconds())) +
          " s)", true);

  nn::NetConfig cfg = nn::net_config_gesture_cnn();
  cfg.train_command = o.command;
  cfg.seed = int64_t(o.seed);
  cfg.data_version = "gesture_strokes v" + std::to_string(kGestureDataVersion) + ", data seed " + std::to_string(o.data_seed);
  tr::TrainNet t;
  if (!tr::train_net_init(cfg, {}, o.seed, t, error)) return false;
  tr::TrainState st;
  st.rng = tr::TrainRng(o.seed);
  if (file_exists(ckpt)) {
    if (!tr::checkpoint_load(ckpt, t, st, error)) return false;
    if (st.counters["seed"] != int64_t(o.seed) || st.counters["data_seed"] != int64_t(o.data_seed) ||
        st.counters["epochs"] != o.epochs || st.counters["batch"] != o.batch ||
        st.counters["data_version"] != kGestureDataVersion) {
      error = "gesture_train: " + ckpt + " is from a run with other settings (seed/data seed/epochs/batch); "
              "remove it to start afresh";
      return false;
    }
    say("resuming from " + ckpt + " at step " + std::to_string(st.step), true);
  }
  st.counters["seed"] = int64_t(o.seed), st.counters["data_seed"] = int64_t(o.data_seed);
  st.counters["epochs"] = o.epochs, st.counters["batch"] = o.batch;
  st.counters["data_version"] = kGestureDataVersion;

  ThreadPool pool(o.threads);
  const int n_train = d.train.count() + d.outliers.count();
  const int64_t steps_per_epoch = n_train / o.batch;  // the last partial batch is dropped
  const int64_t total = steps_per_epoch * o.epochs;
  const int S = kGestureImage * kGestureImage;
  std::vector<float> img(size_t(o.batch) * S), q(size_t(o.batch) * kGestureClasses);
  const Timer t0;
  const int64_t step0 = st.step;
  double loss_avg = 0;
  int64_t epoch_cached = -1;
  std::vector<int> order;
  auto save_ckpt = [&]() { return tr::checkpoint_save(t, st, ckpt, error); };
  while (st.step < total) {
    if (o.max_steps >= 0 && st.step - step0 >= o.max_steps) {
      if (!save_ckpt()) return false;
      report.finished = false;
      report.steps = st.step;
      report.seconds = t0.seconds();
      report.last_loss = loss_avg;
      say("stopped at step " + std::to_string(st.step) + " of " + std::to_string(total) + "; checkpoint " + ckpt, true);
      return true;
    }
    const int64_t epoch = st.step / steps_per_epoch, in_epoch = st.step % steps_per_epoch;
    if (epoch != epoch_cached) order = epoch_order(o.seed, epoch, n_train), epoch_cached = epoch;
    std::fill(q.begin(), q.end(), 0.0f);
    for (int i = 0; i < o.batch; ++i) {
      const int k = order[size_t(in_epoch * o.batch + i)];
      float* row = q.data() + size_t(i) * kGestureClasses;
      if (k < d.train.count()) {
        d.train.image(k, img.data() + size_t(i) * S);
        row[d.train.labels[size_t(k)]] = 1;
      } else {
        d.outliers.image(k - d.train.count(), img.data() + size_t(i) * S);
        for (int c = 0; c < kGestureClasses; ++c) row[c] = 1.0f / kGestureClasses;
      }
    }
    tr::train_forward(t, o.batch, img.data(), nullptr, &pool);
    const double L = tr::softmax_xent(t.outputs[0].data(), q.data(), o.batch, kGestureClasses, t.d_outputs[0].data());
    if (!std::isfinite(L)) {
      error = "gesture_train: loss is not finite at step " + std::to_string(st.step) + " (lower --lr)";
      return false;
    }
    tr::train_backward(t, &pool);
    tr::sgd_step(t, {}, lr_at(o, st.step, total), &pool);
    ++st.step;
    loss_avg = st.step - step0 == 1 ? L : 0.95 * loss_avg + 0.05 * L;
    const double el = t0.seconds();
    const double rate = double(st.step - step0) * o.batch / std::max(1e-9, el);
    char line[256];
    std::snprintf(line, sizeof line, "epoch %lld/%d step %lld/%lld loss %.4f lr %.4g | %.1f img/s | %s elapsed, %s left",
                  (long long)(epoch + 1), o.epochs, (long long)st.step, (long long)total, loss_avg,
                  lr_at(o, st.step - 1, total), rate, format_hms(el).c_str(),
                  format_hms(double(total - st.step) * o.batch / std::max(1e-9, rate)).c_str());
    say(line, false);
    if (st.step % steps_per_epoch == 0) {
      const double acc = trainer_accuracy(t, d.held_out, &pool);
      char e[160];
      std::snprintf(e, sizeof e, "epoch %lld done: loss %.4f, held-out accuracy %.2f%%", (long long)(epoch + 1),
                    loss_avg, 100 * acc);
      say(e, true);
      if (!save_ckpt()) return false;
    } else if (o.checkpoint_every > 0 && st.step % o.checkpoint_every == 0) {
      if (!save_ckpt()) return false;
    }
  }
  // Threshold from the calibration set, then the weights file.
  const double thr = gesture_choose_threshold(trainer_confidence(t, d.calibration, true, &pool),
                                              trainer_confidence(t, d.calibration, false, &pool));
  // The two kind thresholds split the calibration set by the reading: each
  // part's errors count against the whole set, so together they minimise
  // the balanced error of the product path.
  const KindConfidence kg = trainer_kind_confidence(t, d.calibration, true, &pool);
  const KindConfidence ko = trainer_kind_confidence(t, d.calibration, false, &pool);
  const size_t ng = kg.clear.size() + kg.unclear.size(), no = ko.clear.size() + ko.unclear.size();
  const double kind_thr = gesture_choose_threshold(kg.unclear, ko.unclear, ng, no);
  const double clear_thr = gesture_choose_threshold(kg.clear, ko.clear, ng, no);
  nn::WeightsBuilder b;
  tr::train_net_to_builder(t, b);
  nn::weights_builder_set_f64(b, "gesture.threshold", thr);
  nn::weights_builder_set_f64(b, "gesture.kind_threshold", kind_thr);
  nn::weights_builder_set_f64(b, "gesture.clear_kind_threshold", clear_thr);
  nn::weights_builder_set_i64(b, "gesture.data_seed", int64_t(o.data_seed));
  nn::weights_builder_set_i64(b, "gesture.epochs", o.epochs);
  if (!nn::weights_write(b, o.out, error)) return false;
  report.finished = true;
  report.steps = st.step;
  report.seconds = t0.seconds();
  report.last_loss = loss_avg;
  char e[300];
  std::snprintf(e, sizeof e,
                "wrote %s (threshold %.3f, kind threshold %.3f, %.3f with a clear reading: %zu of %zu calibration "
                "gestures, %zu of %zu non-gestures); checkpoint %s kept",
                o.out.c_str(), thr, kind_thr, clear_thr, kg.clear.size(), ng, ko.clear.size(), no, ckpt.c_str());
  say(e, true);
  return true;
}

bool gesture_evaluate(const std::string& weights, int threads, GestureEval& ev, std::string& error,
                      const std::string& independent, const std::string& validation,
                      const std::string& recorded) {
  GestureClassifier c;
  if (!gesture_classifier_load(weights, c, error)) return false;
  nn::WeightsFile f;
  if (!nn::weights_open(weights, f, error)) return false;
  int64_t data_seed = 1;
  if (!nn::weights_get_i64(f, "gesture.data_seed", data_seed, error)) return false;
  GestureStrokeSet ind, val, rec;
  if (!independent.empty() && !gesture_stroke_set_read(independent, ind, error)) return false;
  if (!validation.empty() && !gesture_stroke_set_read(validation, val, error)) return false;
  if (!recorded.empty() && !gesture_stroke_set_read(recorded, rec, error)) return false;
  GestureDataOptions dopt;
  dopt.seed = uint64_t(data_seed);
  dopt.threads = threads;
  GestureData d;
  if (!gesture_data_make(dopt, d, error)) return false;
  ev = GestureEval{};
  ev.threshold = c.threshold;
  ev.kind_threshold = c.kind_threshold;
  ev.clear_kind_threshold = c.clear_kind_threshold;
  std::vector<double> ms;
  // The product path: gesture_classify_stroke (picture, CNN, reading), timed whole.
  auto classify = [&](const Eigen::MatrixX2d& stroke, GestureResult& r) {
    const Timer t0;
    if (!gesture_classify_stroke(c, stroke, r, error)) return false;
    ms.push_back(t0.ms());
    return true;
  };
  auto run = [&](const GestureSet& s, int (*conf)[kGestureClasses], double& acc, double& rej) {
    int ok = 0, refused = 0;
    for (int i = 0; i < s.count(); ++i) {
      GestureResult r;
      if (!classify(s.strokes[size_t(i)], r)) return false;
      conf[s.labels[size_t(i)]][r.best]++;
      ok += r.best == s.labels[size_t(i)];
      refused += r.cls < 0;
    }
    acc = s.count() ? double(ok) / s.count() : 0;
    rej = s.count() ? double(refused) / s.count() : 0;
    return true;
  };
  if (!run(d.held_out, ev.confusion, ev.held_out_accuracy, ev.held_out_rejected) ||
      !run(d.unseen, ev.confusion_unseen, ev.unseen_accuracy, ev.unseen_rejected))
    return false;
  ev.held_out = d.held_out.count(), ev.unseen = d.unseen.count();
  // Share of a non-gesture set that would trigger an edit.
  auto trigger_rate = [&](const GestureSet& set, int& count, double& rate) {
    int trig = 0;
    for (int i = 0; i < set.count(); ++i) {
      GestureResult r;
      if (!classify(set.strokes[size_t(i)], r)) return false;
      trig += r.cls >= 0;
    }
    count = set.count();
    rate = count ? double(trig) / count : 0.0;
    return true;
  };
  if (!trigger_rate(d.non_gesture_test, ev.non_gesture, ev.false_trigger) ||
      !trigger_rate(d.wander_test, ev.wander, ev.false_trigger_wander))
    return false;
  // The outside sets: right means accepted and right; row/column 10 is "none".
  auto outside = [&](const GestureStrokeSet& set, GestureOutsideEval& e) {
    int ok = 0, none_trig = 0;
    for (size_t i = 0; i < set.strokes.size(); ++i) {
      GestureResult r;
      if (!classify(set.strokes[i], r)) return false;
      const int truth = set.labels[i] < 0 ? kGestureClasses : set.labels[i];
      const int got = r.cls < 0 ? kGestureClasses : r.cls;
      e.confusion[truth][got]++;
      if (set.labels[i] >= 0) e.gestures++, ok += got == truth;
      else e.none++, none_trig += r.cls >= 0;
    }
    e.accuracy = e.gestures ? double(ok) / e.gestures : 0;
    e.false_trigger = e.none ? double(none_trig) / e.none : 0;
    return true;
  };
  if (!outside(ind, ev.independent) || !outside(val, ev.validation) || !outside(rec, ev.recorded)) return false;
  std::sort(ms.begin(), ms.end());
  double sum = 0;
  for (double m : ms) sum += m;
  ev.ms_mean = ms.empty() ? 0 : sum / ms.size();
  ev.ms_max = ms.empty() ? 0 : ms.back();
  ev.ms_median = ms.empty() ? 0 : ms[ms.size() / 2];
  return true;
}

}  // namespace s2f::engine
