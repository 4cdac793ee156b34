#include "engine/offline/face_eval.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <thread>

#include "engine/offline/run_util.h"
#include "geom/sketch/rasterize_sketch.h"
#include "geom/mesh/render_shaded.h"
#include "base/timer.h"

namespace s2f::engine {

namespace {

Eigen::Vector3d heat(double t) {  // 0 blue -> cyan -> green -> yellow -> 1 red
  t = std::clamp(t, 0.0, 1.0);
  const double r = std::clamp(1.5 - std::abs(4 * t - 3), 0.0, 1.0);
  const double g = std::clamp(1.5 - std::abs(4 * t - 2), 0.0, 1.0);
  const double b = std::clamp(1.5 - std::abs(4 * t - 1), 0.0, 1.0);
  return {r, g, b};
}

}  // namespace

uint64_t face_test_seed(uint64_t data_seed) { return data_seed ^ 0x7e57ull; }


// Scores a prediction per model (`predict(i, p)` writes model i's n
// coordinates into p) against the ground truth of `models`.
void face_score(const FaceData& d, const std::vector<int>& models,
                const std::function<void(int, Eigen::VectorXf&)>& predict, int threads, FaceEvalResult& out) {
  const long n = d.model.bilinear.n(), nv = n / 3;
  const double s = d.metric.mm_per_unit;
  const long n_ict = std::min<long>(nv, kIctFaceVertices);
  const int N = int(models.size());
  std::vector<double> model_mean(static_cast<size_t>(N)), model_face(static_cast<size_t>(N)),
      model_ict(static_cast<size_t>(N));
  std::vector<Eigen::VectorXd> per_thread_vertex(size_t(std::max(1, threads)), Eigen::VectorXd::Zero(nv));
  const int T = std::max(1, threads);
  std::atomic<int> next{0};
  run_threads(T, [&](int me) {
    Eigen::VectorXf p(n), g(n);
    for (int i; (i = next.fetch_add(1)) < N;) {
      predict(i, p);
      d.coords(models[size_t(i)], g.data());
      double sum = 0, face = 0, ict = 0;
      for (long v = 0; v < nv; ++v) {
        const double cm = double((p.segment<3>(3 * v) - g.segment<3>(3 * v)).norm());
        const double e = s * cm;
        sum += e;
        if (d.metric.face_region[size_t(v)]) face += e;
        if (v < n_ict) ict += 10 * cm;
        per_thread_vertex[size_t(me)][v] += e;
      }
      model_mean[size_t(i)] = sum / nv;
      model_face[size_t(i)] = d.metric.region_count ? face / d.metric.region_count : 0;
      model_ict[size_t(i)] = n_ict ? ict / n_ict : 0;
    }
  });
  out.models = N;
  out.vertex_mm = Eigen::VectorXd::Zero(nv);
  for (const auto& v : per_thread_vertex) out.vertex_mm += v;
  if (N) out.vertex_mm /= N;
  double a = 0, f = 0, c = 0;
  for (int i = 0; i < N; ++i) a += model_mean[size_t(i)], f += model_face[size_t(i)], c += model_ict[size_t(i)];
  out.mean_mm = N ? a / N : 0;
  out.face_mm = N ? f / N : 0;
  out.ict_face_mm = N ? c / N : 0;
  out.median_model_mm = percentile(model_mean, 0.5);
  out.p95_model_mm = percentile(model_mean, 0.95);
}

void face_score_codes(const FaceData& d, const std::vector<int>& models, const Eigen::MatrixXf& U,
                      const Eigen::MatrixXf& W, int threads, FaceEvalResult& out) {
  const geom::BilinearModel& bm = d.model.bilinear;
  face_score(d, models, [&](int i, Eigen::VectorXf& p) {
    Eigen::VectorXf z(bm.core.cols());
    for (int b = 0; b < bm.r_ex(); ++b)
      for (int a = 0; a < bm.r_id(); ++a) z[a + bm.r_id() * b] = U(i, a) * W(i, b);
    p.noalias() = bm.core * z;
  }, threads, out);
}

void face_score_mean_face(const FaceData& d, const std::vector<int>& models, int threads, FaceEvalResult& out) {
  const Eigen::MatrixXd& V = d.model.V_template;
  face_score(d, models, [&](int, Eigen::VectorXf& p) {
    for (long v = 0; v < V.rows(); ++v)
      for (int k = 0; k < 3; ++k) p[3 * v + k] = float(V(v, k));
  }, threads, out);
  out.name = "mean_face";
}

bool face_evaluate(const FaceData& d, FaceRegressor& r, const SketchSet& set, int threads, FaceEvalResult& out,
                   std::string& error) {
  const geom::BilinearModel& bm = d.model.bilinear;
  const int N = set.count();
  Eigen::MatrixXf U(N, bm.r_id()), W(N, bm.r_ex());
  std::vector<float> img(size_t(geom::kSketchSize) * geom::kSketchSize);
  std::vector<int> models(static_cast<size_t>(N));
  double ms = 0;
  for (int e = 0; e < N; ++e) {
    set.image(e, img.data());
    Eigen::VectorXf u, v;
    const Timer t0;
    if (!face_regress(r, img.data(), set.code(e), u, v, error)) return false;
    ms += t0.ms();
    if (u.size() != bm.r_id() || v.size() != bm.r_ex()) return error = "face_evaluate: network and face model disagree on code sizes", false;
    U.row(e) = u.transpose(), W.row(e) = v.transpose();
    models[size_t(e)] = set.model(e);
  }
  face_score_codes(d, models, U, W, threads, out);
  out.name = r.variant;
  out.shape_input = !r.shape() ? "" : r.shape_samples ? "samples" : "code";
  out.shape_labels = !r.shape() ? "" : set.snapped ? "snapped" : "exact";
  out.ms_mean = N ? ms / N : 0;
  return true;
}

void face_evaluate_mmfit(const FaceData& d, const std::vector<int>& models, int threads, FaceEvalResult& out) {
  const geom::BilinearModel& bm = d.model.bilinear;
  std::vector<int> rows;
  for (const geom::CurveHandle& c : d.handles.curves)
    for (int v : c.vertices) rows.push_back(3 * v), rows.push_back(3 * v + 1);
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  const Eigen::VectorXi R = Eigen::Map<const Eigen::VectorXi>(rows.data(), long(rows.size()));
  const int N = int(models.size());
  Eigen::MatrixXf U(N, bm.r_id()), W(N, bm.r_ex());
  const Eigen::VectorXf u0 = bm.mode_id.colwise().mean().transpose().cast<float>();
  const Eigen::VectorXf v0 = bm.mode_ex.colwise().mean().transpose().cast<float>();
  parallel_for_each(N, threads, [&](int i) {
    Eigen::VectorXf g(bm.n()), u = u0, v = v0;
    d.coords(models[size_t(i)], g.data());
    geom::bilinear_fit(bm, g, R, 10, 1e-6, u, v);
    U.row(i) = u.transpose(), W.row(i) = v.transpose();
  });
  out.name = "mm_fitting";
  face_score_codes(d, models, U, W, threads, out);
  out.ms_mean = 0;
}

bool face_check(const FaceData& d, FaceRegressor& r, int threads, FaceEvalResult& out, std::string& error) {
  std::vector<int> models(d.test.begin(), d.test.begin() + std::min<size_t>(d.test.size(), kFaceCheckModels));
  SketchSetOptions so;
  so.wrinkles = r.wrinkles;
  so.shape_samples = r.shape_samples;
  so.seed = face_test_seed(uint64_t(r.data_seed));
  so.threads = threads;
  SketchSet set;
  return sketch_set_make(d, models, so, set, error) && face_evaluate(d, r, set, threads, out, error);
}

geom::Image face_error_map(const FaceData& d, const Eigen::VectorXd& vertex_mm, double max_mm, int size) {
  Eigen::MatrixXd C(vertex_mm.size(), 3);
  for (long v = 0; v < vertex_mm.size(); ++v) C.row(v) = heat(vertex_mm[v] / max_mm).transpose();
  geom::ShadedView view;
  view.pixels_per_cm = 9.0 * 256 / 320;  // the head fits at 320 px
  view.center_y = 1;
  geom::Image out(2 * size, size + 40, 3, 255);
  for (int k = 0; k < 2; ++k) {
    view.yaw_degrees = k == 0 ? 0 : 60;
    geom::image_paste(geom::render_shaded(d.model.V_template, d.model.F, size, size, view, &C), k * size, 0, out);
  }
  for (int x = 10; x < 2 * size - 10; ++x)  // colour bar: 0 mm at the left, max_mm at the right
    for (int y = size + 6; y < size + 22; ++y) {
      const Eigen::Vector3d c = heat(double(x - 10) / (2 * size - 21));
      for (int ch = 0; ch < 3; ++ch) out.at(x, y)[ch] = uint8_t(255 * c[ch]);
    }
  return out;
}

}  // namespace s2f::engine
