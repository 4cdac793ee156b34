#include "engine/offline/face_train.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <new>

#include "engine/offline/face_eval.h"
#include "engine/offline/run_util.h"
#include "nn/train/adam.h"
#include "nn/train/checkpoint.h"
#include "nn/train/loss.h"
#include "nn/train/sgd.h"
#include "nn/train/train_net.h"
#include "base/timer.h"

namespace s2f::engine {

namespace {

namespace tr = nn::train;

std::vector<int> shuffled(uint64_t seed, int n) {
  std::vector<int> v(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) v[size_t(i)] = i;
  tr::TrainRng r(seed);
  for (int i = n - 1; i > 0; --i) std::swap(v[size_t(i)], v[size_t(r.next() % uint64_t(i + 1))]);
  return v;
}

// Copies same-named, same-shaped parameters of `from` into `to` (the
// classifier's "id."/"expr." branches feed the regressor's "u."/"v."),
// output layers excepted. Returns how many were copied.
int copy_params(const tr::TrainNet& from, tr::TrainNet& to) {
  auto find = [&](const std::string& name, const std::vector<int64_t>& dims) -> const tr::TrainParam* {
    for (const tr::TrainParam& q : from.params)
      if (q.name == name && q.dims == dims) return &q;
    return nullptr;
  };
  int n = 0;
  for (tr::TrainParam& p : to.params) {
    const tr::TrainParam* q = find(p.name, p.dims);
    if (!q && p.name.find(".out.") == std::string::npos) {  // classifier branches feed the regressor's
      if (p.name.rfind("u.", 0) == 0) q = find("id." + p.name.substr(2), p.dims);
      if (p.name.rfind("v.", 0) == 0) q = find("expr." + p.name.substr(2), p.dims);
    }
    if (q) p.value = q->value, ++n;
  }
  return n;
}

// Folds code = mean + R^-1 y into the output layer of branch `b`
// (weights [out][in]): W' = R^-1 W, bias' = R^-1 bias + mean.
void fold_code_map(tr::TrainNet& t, const std::string& b, const Eigen::MatrixXf& R_inv, const Eigen::VectorXf& mean) {
  tr::TrainParam* w = tr::train_net_find(t, b + ".out.weight");
  tr::TrainParam* bias = tr::train_net_find(t, b + ".out.bias");
  if (!w || !bias) return;
  const long out = R_inv.rows(), in = long(w->value.size()) / out;
  Eigen::Map<Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> W(w->value.data(), out, in);
  Eigen::Map<Eigen::VectorXf> B(bias->value.data(), out);
  W = (R_inv * W).eval();
  B = (R_inv * B + mean).eval();
}

struct Batch {
  std::vector<float> img, features, shape, target_u, target_v, q_id, q_ex;
  std::vector<int> models;
};

struct Stage {
  int index = 0;  // 1, 2, 3
  bool head = false;  // step 3 with the convolutions still frozen (its first part)
  const char* what = "";
  std::string tag;    // checkpoint suffix: step1, step2, step3h, step3
  nn::NetConfig config;
  std::vector<int> entries;  // usable training slots (stage 1: pack models only)
  int epochs = 0;
  float lr = 0;
  int64_t steps_per_epoch = 0, total = 0;
  int64_t log_offset = 0;  // step 3's all-layer part continues the head's curve
};

// Per tensor: each of the T trainable tensors is clipped to max_norm / sqrt(T)
// (so the whole stays within max_norm), where one global norm would let the
// largest layers set every layer's step and starve the small ones.
bool clip_gradients_per_tensor(tr::TrainNet& t, double max_norm) {
  int T = 0;
  for (const tr::TrainParam& p : t.params) T += p.frozen ? 0 : 1;
  if (!(max_norm > 0) || T == 0) return false;
  const double limit = max_norm / std::sqrt(double(T));
  bool any = false;
  for (tr::TrainParam& p : t.params) {
    if (p.frozen) continue;
    double sq = 0;
    for (float g : p.grad) sq += double(g) * g;
    const double norm = std::sqrt(sq);
    if (!(norm > limit)) continue;
    const float s = float(limit / norm);
    for (float& g : p.grad) g *= s;
    any = true;
  }
  return any;
}

// Scales all gradients down to a global norm of at most `max_norm`: the
// regression losses start far from their minimum and SGD would blow up.
// True when it clipped.
bool clip_gradients(tr::TrainNet& t, double max_norm) {
  if (!(max_norm > 0)) return false;
  double sq = 0;
  for (const tr::TrainParam& p : t.params)
    if (!p.frozen)
      for (float g : p.grad) sq += double(g) * g;
  const double norm = std::sqrt(sq);
  if (!(norm > max_norm)) return false;
  const float s = float(max_norm / norm);
  for (tr::TrainParam& p : t.params)
    if (!p.frozen)
      for (float& g : p.grad) g *= s;
  return true;
}

// The conv features of every entry of `set` (entries x feature size), in
// batches through the frozen image layers of `t`. False when out of memory.
bool cache_features(tr::TrainNet& t, const SketchSet& set, int batch, ThreadPool& pool,
                    std::vector<float>& out, int64_t& size,
                    const std::function<void(const std::string&, bool)>& say) {
  size = t.layers[size_t(tr::train_net_feature_layer(t))].size();
  const int S = geom::kSketchSize * geom::kSketchSize, N = set.count();
  try {
    out.assign(size_t(N) * size_t(size), 0.0f);
  } catch (const std::bad_alloc&) {
    return false;
  }
  std::vector<float> img(size_t(batch) * S);
  const Timer t0;
  for (int e0 = 0; e0 < N; e0 += batch) {
    const int n = std::min(batch, N - e0);
    for (int i = 0; i < n; ++i) set.image(e0 + i, img.data() + size_t(i) * S);
    tr::train_features(t, n, img.data(), out.data() + size_t(e0) * size_t(size), &pool);
    if ((e0 / batch) % 20 == 0) {
      char b[128];
      std::snprintf(b, sizeof b, "conv features of %d sketches: %.0f%%", N, 100.0 * e0 / N);
      say(b, false);
    }
  }
  char b[128];
  std::snprintf(b, sizeof b, "conv features of %d sketches (%.0f MB) in %.0f s", N,
                double(out.size()) * 4 / 1e6, t0.seconds());
  say(b, true);
  return true;
}

float lr_at(float base, int64_t step, int64_t total) {
  const double f = double(step) / double(std::max<int64_t>(1, total));
  return base * (f < 0.7 ? 1.0f : f < 0.9 ? 0.1f : 0.01f);
}

}  // namespace

InputNorm shape_input_norm(const SketchSet& set) {
  InputNorm n;
  const int N = set.count();
  const int K = set.code_size;
  // Over the entries where the input is there (a missing curve's samples are NaN).
  std::vector<double> s(size_t(K), 0.0), sq(size_t(K), 0.0), count(size_t(K), 0.0);
  for (int e = 0; e < N; ++e)
    for (int i = 0; i < K; ++i) {
      const double x = set.code(e)[i];
      if (std::isnan(x)) continue;
      s[size_t(i)] += x, sq[size_t(i)] += x * x, count[size_t(i)] += 1;
    }
  for (int i = 0; i < K; ++i) {
    const double c = count[size_t(i)];
    const double m = c > 0 ? s[size_t(i)] / c : 0, var = c > 0 ? sq[size_t(i)] / c - m * m : 0;
    n.mean.push_back(float(m));
    n.inv_std.push_back(var > 1e-12 ? float(1 / std::sqrt(var)) : 1.0f);
  }
  return n;
}

void normalise_code(const InputNorm& n, const float* code, float* out) {
  // NaN (a missing curve) reads as the mean, as FaceRegressor's shape_fill makes it at run time.
  for (size_t i = 0; i < n.mean.size(); ++i) out[i] = std::isnan(code[i]) ? 0.0f : (code[i] - n.mean[i]) * n.inv_std[i];
}

void fold_input_norm(tr::TrainNet& t, const InputNorm& n) {
  for (const tr::TrainLayer& l : t.layers) {
    if (l.op != tr::LayerOp::fc || l.in0 != tr::kTrainShape) continue;
    std::vector<float>& W = t.params[size_t(l.weight)].value;
    std::vector<float>& B = t.params[size_t(l.bias)].value;
    for (int o = 0; o < l.c; ++o) {
      double shift = 0;
      for (int i = 0; i < l.in; ++i) {
        float& w = W[size_t(o) * l.in + i];
        w *= n.inv_std[size_t(i)];
        shift += double(w) * n.mean[size_t(i)];
      }
      B[size_t(o)] -= float(shift);
    }
  }
}

bool face_variant(const std::string& name, FaceVariant& v, std::string& error) {
  v = FaceVariant{};
  v.name = name;
  if (name == "pixel_shape_cnn") v.config = nn::net_config_pixel_shape_cnn(false);
  else if (name == "pixel_cnn") v.config = nn::net_config_pixel_cnn(false);
  else if (name == "pixel_cnn_wrinkle") v.config = nn::net_config_pixel_cnn(false), v.wrinkles = false;
  else if (name == "shape_nn") v.config = nn::net_config_shape_nn(false);
  else if (name == "pixel_cnn_single") v.config = nn::net_config_pixel_cnn_single(false);
  else {
    error = "face_variant: unknown network '" + name +
            "' (pixel_shape_cnn, pixel_cnn, pixel_cnn_wrinkle, shape_nn, pixel_cnn_single)";
    return false;
  }
  return true;
}

bool face_train(const FaceTrainOptions& o, FaceTrainReport& report, std::string& error) {
  report = FaceTrainReport{};
  FaceVariant var;
  if (!face_variant(o.variant, var, error)) return false;
  if (o.batch < 2 || o.threads < 1 || o.sketch_variants < 1 || o.out.empty()) {
    error = "face_train: batch must be >= 2, threads and sketch variants >= 1, and an output file given";
    return false;
  }
  for (int s = 0; s < 3; ++s)
    if (o.epochs[s] < 0 || !(o.lr[s] > 0)) {
      error = "face_train: epochs must be >= 0 and rates > 0";
      return false;
    }
  if (o.head_epochs < 0 || (o.head_epochs > 0 && !(o.head_lr > 0))) {
    error = "face_train: head epochs must be >= 0 with a rate > 0";
    return false;
  }
  auto say = [&](const std::string& s, bool final) {
    if (o.progress) o.progress(s, final);
  };
  const Timer t_start;
  FaceDataOptions dopt;
  dopt.model_dir = o.model_dir;
  dopt.seed = o.data_seed;
  dopt.threads = o.threads;
  dopt.handle_weight = o.handle_weight;
  dopt.progress = say;
  dopt.cache_interpolated = o.limit_models <= 0;
  dopt.fresh_train = o.fresh_faces;
  dopt.new_faces = o.fresh_faces > 0 ? std::max(0, o.val_models) : 0;
  dopt.train_interpolated = o.train_interpolated;
  FaceData d;
  if (!face_data_load(dopt, d, error)) return false;
  SketchSetOptions so;
  so.variants = o.sketch_variants;
  so.wrinkles = var.wrinkles;
  so.conventions = o.conventions;
  so.jaw_outline = o.conventions ? o.jaw_outline : 0;
  so.extra_lines = o.conventions ? o.extra_lines : 0;
  so.rule_ears = o.conventions ? o.rule_ears : 0;
  so.seed = o.data_seed;
  so.threads = o.threads;
  so.shape_samples = o.shape_samples && var.shape();
  SketchSet train_set, val_set;
  if (o.limit_models > 0 && size_t(o.limit_models) < d.train.size()) {
    // Keep both kinds when there are fresh faces: the first of the database's and of the fresh ones.
    std::vector<int> keep(d.train.begin(), d.train.begin() + o.limit_models / (o.fresh_faces > 0 ? 2 : 1));
    if (o.fresh_faces > 0)
      for (int m : d.train)
        if (d.is_fresh(m) && int(keep.size()) < o.limit_models) keep.push_back(m);
    d.train = keep;
  }
  if (!sketch_set_make(d, d.train, so, train_set, error, [&](double f) {
        char b[96];
        std::snprintf(b, sizeof b, "rendering %d training sketches: %.0f%%", int(d.train.size()) * so.variants, 100 * f);
        say(b, false);
      }))
    return false;
  // Validation: the first val_models test models, one sketch each (the eval's seed).
  SketchSetOptions vo = so;
  vo.variants = 1;
  vo.seed = o.data_seed ^ 0x7e57ull;
  const std::vector<int>& val_from = d.test_new.empty() ? d.test : d.test_new;
  std::vector<int> val_models(val_from.begin(),
                              val_from.begin() + std::min<size_t>(val_from.size(), size_t(std::max(0, o.val_models))));
  if (!sketch_set_make(d, val_models, vo, val_set, error)) return false;
  if (var.shape() && !o.snapped_from.empty()) {
    say("snapping PixelCNN's curves onto the training sketches", true);
    if (!sketch_set_snap(d, dopt.model_dir, o.snapped_from, o.threads, train_set, error) ||
        !sketch_set_snap(d, dopt.model_dir, o.snapped_from, o.threads, val_set, error))
      return false;
  }
  say("building the vertex-loss Gram matrix", true);
  VertexLoss vl;
  std::vector<int> loss_models = d.train;
  loss_models.insert(loss_models.end(), val_models.begin(), val_models.end());
  if (!vertex_loss_build(d, loss_models, o.threads, vl, error)) return false;
  report.seconds_data = t_start.seconds();
  char info[256];
  std::snprintf(info, sizeof info, "data: %d train models x %d sketches, %zu test models (%zu for the curve); "
                "%ld shape-fit failures; %.0f s", int(d.train.size()), so.variants, d.test.size(), val_models.size(),
                train_set.fit_failures, report.seconds_data);
  say(info, true);

  const int ru = d.model.bilinear.r_id(), rv = d.model.bilinear.r_ex();
  // Outputs live in the whitened code space (CodeMap); targets per model there.
  Eigen::VectorXf u_mean = Eigen::VectorXf::Zero(ru), v_mean = Eigen::VectorXf::Zero(rv);
  for (int m : d.train) u_mean += d.U.row(m).transpose(), v_mean += d.W.row(m).transpose();
  u_mean /= float(d.train.size()), v_mean /= float(d.train.size());
  const CodeMap cm = code_map_build(vl, u_mean, v_mean);
  Eigen::MatrixXf Yu(ru, d.n_models), Yv(rv, d.n_models);
  for (int m = 0; m < d.n_models; ++m)
    code_map_outputs(cm, d.U.row(m).transpose(), d.W.row(m).transpose(), Yu.col(m).data(), Yv.col(m).data());
  nn::NetConfig cfg = var.config;
  if (var.shape()) cfg.shape_dim = train_set.code_size;
  for (nn::BranchConfig& b : cfg.branches) b.out = b.name == "u" ? ru : rv;  // the model's mode counts
  cfg.train_command = o.command;
  cfg.seed = int64_t(o.seed);
  cfg.data_version = "face_data v" + std::to_string(kFaceDataVersion) + ", data seed " + std::to_string(o.data_seed) +
                     ", " + std::to_string(o.sketch_variants) + " sketches per model" + (var.wrinkles ? "" : ", no wrinkles") +
                     (o.fresh_faces > 0 ? ", " + std::to_string(o.fresh_faces) + " fresh faces" : "") +
                     (o.train_interpolated ? "" : ", no interpolated faces") + (o.conventions ? ", drawing conventions" : "") +
                     (so.shape_samples ? ", curve samples" : "") +
                     (var.shape() && !o.snapped_from.empty() ? ", shape inputs snapped by " + o.snapped_from : "");

  std::vector<Stage> stages;
  {
    std::vector<int> all(size_t(train_set.models.size())), pack_only;
    for (size_t s = 0; s < all.size(); ++s) {
      all[s] = int(s);
      if (d.is_pack(train_set.models[s])) pack_only.push_back(int(s));
    }
    if (var.image()) {
      Stage s1;
      s1.index = 1, s1.what = "classifier", s1.config = nn::net_config_classifier(false), s1.entries = pack_only;
      stages.push_back(s1);
    }
    Stage s2;
    s2.index = 2, s2.what = "u-v regression", s2.config = cfg, s2.entries = all;
    stages.push_back(s2);
    Stage s3 = s2;
    s3.index = 3, s3.what = "vertex loss";
    if (var.image() && o.head_epochs > 0) {
      Stage h = s3;
      h.head = true, h.what = "vertex loss, convs frozen", h.tag = "step3h", h.epochs = o.head_epochs, h.lr = o.head_lr;
      stages.push_back(h);
    }
    stages.push_back(s3);
    for (Stage& s : stages) {
      if (s.tag.empty()) s.tag = "step" + std::to_string(s.index), s.epochs = o.epochs[s.index - 1], s.lr = o.lr[s.index - 1];
      s.steps_per_epoch = int64_t(s.entries.size()) / o.batch;
      s.total = s.steps_per_epoch * s.epochs;
    }
    if (stages.size() >= 2 && stages[stages.size() - 2].head) stages.back().log_offset = stages[stages.size() - 2].total;
  }
  const std::string ckpt_base = o.checkpoint.empty() ? o.out + ".ckpt" : o.checkpoint;
  const std::string log_path = o.log.empty() ? o.out + ".log.csv" : o.log;
  FILE* log = std::fopen(log_path.c_str(), "a");
  if (!log) {
    error = "face_train: cannot write " + log_path;
    return false;
  }
  struct Closer {
    FILE* f;
    ~Closer() { std::fclose(f); }
  } closer{log};
  if (std::ftell(log) == 0) std::fprintf(log, "stage,step,epoch,loss,val_rms_mm,lr,seconds\n");

  ThreadPool pool(o.threads);
  const InputNorm code_norm = shape_input_norm(train_set);
  const int S = geom::kSketchSize * geom::kSketchSize;
  Batch bt;
  bt.img.resize(size_t(o.batch) * S);
  bt.shape.resize(size_t(o.batch) * size_t(train_set.code_size));
  bt.target_u.resize(size_t(o.batch) * ru);
  bt.target_v.resize(size_t(o.batch) * rv);
  bt.q_id.resize(size_t(o.batch) * d.pack.n_rows);
  bt.q_ex.resize(size_t(o.batch) * d.pack.n_expressions);
  std::vector<float> du(size_t(o.batch) * ru), dv(size_t(o.batch) * rv);
  const int64_t step_budget = o.max_steps;
  int64_t steps_this_run = 0;
  int64_t all_total = 0, all_done = 0;
  for (const Stage& s : stages) all_total += s.total;
  tr::TrainNet prev;  // the previous stage's network
  std::vector<float> features;  // frozen conv features per training sketch (steps 2, 3h)
  int64_t feature_size = 0;
  bool have_prev = false;
  const Timer t0;

  // Validation: weighted RMS vertex error (ICT mm) of the current regressor.
  auto validate = [&](tr::TrainNet& t) {
    double sum = 0;
    int n = 0;
    for (int e0 = 0; e0 < val_set.count(); e0 += o.batch) {
      const int cnt = std::min(o.batch, val_set.count() - e0);
      std::vector<int> models;
      for (int i = 0; i < cnt; ++i) {
        val_set.image(e0 + i, bt.img.data() + size_t(i) * S);
        normalise_code(code_norm, val_set.code(e0 + i), bt.shape.data() + size_t(i) * size_t(train_set.code_size));
        models.push_back(val_set.model(e0 + i));
      }
      tr::train_forward(t, cnt, var.image() ? bt.img.data() : nullptr, var.shape() ? bt.shape.data() : nullptr, &pool);
      sum += cnt * vertex_loss_batch(vl, cm, t.outputs[0].data(), t.outputs[1].data(), models, du.data(), dv.data());
      n += cnt;
    }
    return n ? std::sqrt(sum / n) : 0.0;
  };

  for (const Stage& sg : stages) {
    const std::string ckpt = ckpt_base + "." + sg.tag;
    tr::TrainNet t;
    if (!tr::train_net_init(sg.config, {}, o.seed + uint64_t(sg.index), t, error)) return false;
    tr::TrainState st;
    st.rng = tr::TrainRng(o.seed + uint64_t(sg.index));
    // The settings a checkpoint must have been made with.
    std::map<std::string, int64_t> settings = {
        {"seed", int64_t(o.seed)},        {"data_seed", int64_t(o.data_seed)},
        {"epochs", sg.epochs}, {"batch", o.batch},
        {"sketch_variants", o.sketch_variants}, {"data_version", kFaceDataVersion},
        {"fresh_faces", o.fresh_faces}, {"train_interpolated", o.train_interpolated ? 1 : 0},
        {"conventions", o.conventions ? 1 : 0}};
    if (o.jaw_outline > 0) settings["jaw_outline_pct"] = int64_t(std::lround(100 * o.jaw_outline));
    if (o.extra_lines > 0) settings["extra_lines_pct"] = int64_t(std::lround(100 * o.extra_lines));
    if (o.rule_ears > 0) settings["rule_ears_pct"] = int64_t(std::lround(100 * o.rule_ears));
    if (sg.index >= 2) settings["shape_input_norm"] = 1;  // regressors train on standardised codes
    const bool adam = o.adam && sg.index == 3 && !sg.head;
    if (adam) settings["adam"] = 1;
    const bool resumed = file_exists(ckpt);
    if (resumed) {
      if (!tr::checkpoint_load(ckpt, t, st, error)) return false;
      if (st.counters != settings) {
        error = "face_train: " + ckpt + " is from a run with other settings; remove it to start afresh";
        return false;
      }
    } else if (have_prev) {
      const int n = copy_params(prev, t);
      say(sg.tag + ": " + std::to_string(n) + " tensors from the step before", true);
    }
    st.counters = settings;
    // Step 2 freezes the convolutions: their features are computed once per
    // cached sketch and the epochs train the fully connected layers only.
    // Step 3's head part keeps them frozen (the same features: reused).
    const bool frozen_convs = (sg.index == 2 || sg.head) && var.image();
    if (frozen_convs) {
      tr::train_net_freeze(t, "conv", true);
      if (st.step < sg.total && features.empty() &&
          !cache_features(t, train_set, o.batch, pool, features, feature_size, say)) {
        error = "face_train: out of memory for the conv feature cache (steps 2 and 3h)";
        return false;
      }
    }
    bt.features.resize(size_t(o.batch) * size_t(feature_size));
    if (!frozen_convs) std::vector<float>().swap(features);  // the convs train from here on
    if (resumed && st.step < sg.total) say("resuming " + sg.tag + " from " + ckpt + " at " + std::to_string(st.step), true);
    auto save = [&]() { return tr::checkpoint_save(t, st, ckpt, error); };
    const int64_t stage_step0 = st.step;
    const Timer ts;
    double loss_avg = 0;
    int64_t clipped = 0;  // steps of this run whose gradient was clipped
    int64_t epoch_cached = -1;
    std::vector<int> order;
    while (st.step < sg.total) {
      if (step_budget >= 0 && steps_this_run >= step_budget) {
        if (!save()) return false;
        report.steps = steps_this_run;
        report.seconds = t_start.seconds();
        say("stopped in " + sg.tag + " at " + std::to_string(st.step) + " of " +
                std::to_string(sg.total) + "; checkpoint " + ckpt + " (rerun the command to resume)", true);
        return true;
      }
      const int64_t epoch = st.step / sg.steps_per_epoch, in_epoch = st.step % sg.steps_per_epoch;
      if (epoch != epoch_cached)
        order = shuffled(o.seed * 1000003ull + uint64_t(sg.index) * 7919ull + uint64_t(epoch), int(sg.entries.size())),
        epoch_cached = epoch;
      bt.models.clear();
      if (sg.index == 1) std::fill(bt.q_id.begin(), bt.q_id.end(), 0.0f), std::fill(bt.q_ex.begin(), bt.q_ex.end(), 0.0f);
      for (int i = 0; i < o.batch; ++i) {
        const int slot = sg.entries[size_t(order[size_t(in_epoch * o.batch + i)])];
        // Each epoch sees one of the model's cached sketches, in turn.
        const int e = slot * train_set.variants + int((uint64_t(epoch) + uint64_t(slot)) % uint64_t(train_set.variants));
        const int m = train_set.model(e);
        bt.models.push_back(m);
        if (frozen_convs)
          std::copy_n(features.data() + size_t(e) * feature_size, feature_size, bt.features.data() + size_t(i) * feature_size);
        else if (var.image())
          train_set.image(e, bt.img.data() + size_t(i) * S);
        normalise_code(code_norm, train_set.code(e), bt.shape.data() + size_t(i) * size_t(train_set.code_size));
        std::copy(Yu.col(m).data(), Yu.col(m).data() + ru, bt.target_u.data() + size_t(i) * ru);
        std::copy(Yv.col(m).data(), Yv.col(m).data() + rv, bt.target_v.data() + size_t(i) * rv);
        if (sg.index == 1) {
          bt.q_id[size_t(i) * d.pack.n_rows + d.row(m)] = 1;
          bt.q_ex[size_t(i) * d.pack.n_expressions + d.expression(m)] = 1;
        }
      }
      const bool has_shape = sg.config.shape_dim > 0;
      if (frozen_convs)
        tr::train_forward_features(t, o.batch, bt.features.data(), has_shape ? bt.shape.data() : nullptr, &pool);
      else
        tr::train_forward(t, o.batch, var.image() ? bt.img.data() : nullptr, has_shape ? bt.shape.data() : nullptr, &pool);
      double L = 0;
      if (sg.index == 1) {
        L = tr::softmax_xent(t.outputs[0].data(), bt.q_id.data(), o.batch, d.pack.n_rows, t.d_outputs[0].data()) +
            tr::softmax_xent(t.outputs[1].data(), bt.q_ex.data(), o.batch, d.pack.n_expressions, t.d_outputs[1].data());
      } else if (sg.index == 2) {
        L = tr::l2_loss(t.outputs[0].data(), bt.target_u.data(), nullptr, o.batch, ru, t.d_outputs[0].data()) +
            tr::l2_loss(t.outputs[1].data(), bt.target_v.data(), nullptr, o.batch, rv, t.d_outputs[1].data());
      } else {
        L = vertex_loss_batch(vl, cm, t.outputs[0].data(), t.outputs[1].data(), bt.models,
                              t.d_outputs[0].data(), t.d_outputs[1].data());
      }
      if (!std::isfinite(L)) {
        error = "face_train: loss is not finite in step " + std::to_string(sg.index) + " at " + std::to_string(st.step) +
                " (lower the rate)";
        return false;
      }
      tr::train_backward(t, &pool);
      clipped += (o.clip_per_tensor ? clip_gradients_per_tensor(t, o.clip) : clip_gradients(t, o.clip)) ? 1 : 0;
      const float lr = lr_at(sg.lr, st.step, sg.total);
      if (adam)
        tr::adam_step(t, {}, lr, st.step + 1, &pool);
      else
        tr::sgd_step(t, {}, lr, &pool);
      ++st.step, ++steps_this_run;
      loss_avg = st.step - stage_step0 == 1 ? L : 0.98 * loss_avg + 0.02 * L;
      const double el = ts.seconds();
      const double rate = double(st.step - stage_step0) * o.batch / std::max(1e-9, el);
      const int64_t left_all = all_total - all_done - st.step;
      char line[300];
      std::snprintf(line, sizeof line,
                    "step %d (%s) epoch %lld/%d batch %lld/%lld loss %.4f%s lr %.3g clipped %.0f%% | %.0f img/s | %s, %s left (all steps %s)",
                    sg.index, sg.what, (long long)(epoch + 1), sg.epochs, (long long)st.step,
                    (long long)sg.total, loss_avg, sg.index == 3 ? " mm^2" : "", lr,
                    100.0 * double(clipped) / double(st.step - stage_step0), rate, format_hms(el).c_str(),
                    format_hms(double(sg.total - st.step) * o.batch / std::max(1e-9, rate)).c_str(),
                    format_hms(double(left_all) * o.batch / std::max(1e-9, rate)).c_str());
      say(line, false);
      const bool epoch_end = st.step % sg.steps_per_epoch == 0;
      if (st.step % 20 == 0 || epoch_end) {
        double val = -1;
        if (epoch_end && sg.index >= 2) val = validate(t), report.val_rms_mm = val;
        std::fprintf(log, "%d,%lld,%.4f,%.6g,%.6g,%.4g,%.1f\n", sg.index, (long long)(sg.log_offset + st.step),
                     double(sg.log_offset + st.step) / sg.steps_per_epoch, loss_avg, val, lr, t0.seconds());
        std::fflush(log);
        if (epoch_end) {
          char e[200];
          std::snprintf(e, sizeof e, "%s epoch %lld done: loss %.4f%s", sg.tag.c_str(), (long long)(epoch + 1), loss_avg,
                        val >= 0 ? (", test RMS " + std::to_string(val).substr(0, 6) + " mm (weighted, 500 models)").c_str() : "");
          say(e, true);
        }
      }
      if (epoch_end || (o.checkpoint_every > 0 && st.step % o.checkpoint_every == 0))
        if (!save()) return false;
    }
    if ((!resumed || stage_step0 < sg.total) && !save()) return false;
    all_done += sg.total;
    prev = std::move(t);
    have_prev = true;
  }
  // The regressor of step 3, scale folded in, with what it was trained on.
  fold_code_map(prev, "u", cm.R_u_inv, cm.u_mean);
  fold_code_map(prev, "v", cm.R_v_inv, cm.v_mean);
  fold_input_norm(prev, code_norm);
  nn::WeightsBuilder b;
  tr::train_net_to_builder(prev, b);
  nn::weights_builder_set_str(b, "face.variant", var.name);
  nn::weights_builder_set_i64(b, "face.data_seed", int64_t(o.data_seed));
  nn::weights_builder_set_i64(b, "face.wrinkles", var.wrinkles ? 1 : 0);
  nn::weights_builder_set_i64(b, "face.data_version", kFaceDataVersion);
  nn::weights_builder_set_i64(b, "face.fresh_faces", o.fresh_faces);
  nn::weights_builder_set_i64(b, "face.conventions", o.conventions ? 1 : 0);
  if (o.conventions && o.jaw_outline > 0) nn::weights_builder_set_f64(b, "face.jaw_outline", o.jaw_outline);
  if (o.conventions && o.extra_lines > 0) nn::weights_builder_set_f64(b, "face.extra_lines", o.extra_lines);
  if (o.conventions && o.rule_ears > 0) nn::weights_builder_set_f64(b, "face.rule_ears", o.rule_ears);
  nn::weights_builder_set_str(b, "face.shape_input", so.shape_samples ? "samples" : "code");
  // Which labels the shape input was made from: eval scores a network on the
  // inputs it was trained on.
  if (var.shape()) nn::weights_builder_set_str(b, "face.shape_labels", o.snapped_from.empty() ? "exact" : "snapped");
  if (so.shape_samples)  // what a missing curve's samples read as
    nn::weights_builder_add_f32(b, "shape.fill", nn::DType::f32, {int64_t(code_norm.mean.size())},
                                code_norm.mean.data());
  nn::weights_builder_set_f64(b, "face.handle_weight", o.handle_weight);
  nn::weights_builder_set_i64(b, "face.epochs1", o.epochs[0]);
  nn::weights_builder_set_i64(b, "face.epochs2", o.epochs[1]);
  nn::weights_builder_set_i64(b, "face.epochs3", o.epochs[2]);
  nn::weights_builder_set_i64(b, "face.head_epochs", var.image() ? o.head_epochs : 0);
  // The figure CI checks the committed file against: the product path on the
  // first kFaceCheckModels test models.
  const std::string tmp = o.out + ".unchecked";
  if (!nn::weights_write(b, tmp, error)) return false;
  FaceRegressor reg;
  if (!face_regressor_load(tmp, 1, reg, error)) return false;
  FaceEvalResult check;
  if (!face_check(d, reg, o.threads, check, error)) return false;
  std::remove(tmp.c_str());
  nn::weights_builder_set_i64(b, "face.check_models", check.models);
  nn::weights_builder_set_f64(b, "face.check_mm", check.mean_mm);
  if (!nn::weights_write(b, o.out, error)) return false;
  char msg[160];
  std::snprintf(msg, sizeof msg, "check: %.4f mm mean vertex error on the first %d test models", check.mean_mm, check.models);
  say(msg, true);
  report.finished = true;
  report.steps = steps_this_run;
  report.seconds = t_start.seconds();
  say("wrote " + o.out, true);
  return true;
}

}  // namespace s2f::engine
