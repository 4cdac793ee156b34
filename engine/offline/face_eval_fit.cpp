#include "engine/offline/face_eval_fit.h"

#include <algorithm>

#include "base/timer.h"
#include "engine/offline/run_util.h"
#include "geom/sketch/rasterize_sketch.h"

namespace s2f::engine {

namespace {

// Mean vertex distances (mm, all vertices, the face region, ICT mm over its face area) of meshes to
// their models' ground truth, accumulated one mesh at a time, as
// face_score_codes reports them for codes.
struct MeshScore {
  const FaceData& d;
  std::vector<double> model_mean, model_face, model_ict;
  Eigen::VectorXd vertex_mm;
  std::vector<float> g;
  explicit MeshScore(const FaceData& data)
      : d(data), vertex_mm(Eigen::VectorXd::Zero(data.model.bilinear.n() / 3)), g(size_t(data.model.bilinear.n())) {}
  void add(int model, const Eigen::MatrixXd& V) {
    d.coords(model, g.data());
    const double s = d.metric.mm_per_unit;
    const Eigen::Index n_ict = std::min<Eigen::Index>(vertex_mm.size(), kIctFaceVertices);
    double sum = 0, face = 0, ict = 0;
    for (Eigen::Index v = 0; v < vertex_mm.size(); ++v) {
      const Eigen::Vector3d t(g[size_t(3 * v)], g[size_t(3 * v + 1)], g[size_t(3 * v + 2)]);
      const double cm = (V.row(v).transpose() - t).norm(), e = s * cm;
      sum += e;
      if (d.metric.face_region[size_t(v)]) face += e;
      if (v < n_ict) ict += 10 * cm;
      vertex_mm[v] += e;
    }
    model_mean.push_back(sum / double(vertex_mm.size()));
    model_face.push_back(d.metric.region_count ? face / double(d.metric.region_count) : 0);
    model_ict.push_back(n_ict ? ict / double(n_ict) : 0);
  }
  void result(const std::string& name, double ms, FaceEvalResult& out) const {
    const int N = int(model_mean.size());
    out = FaceEvalResult();
    out.name = name, out.models = N, out.ms_mean = ms;
    out.vertex_mm = N ? Eigen::VectorXd(vertex_mm / N) : vertex_mm;
    for (int i = 0; i < N; ++i)
      out.mean_mm += model_mean[size_t(i)] / N, out.face_mm += model_face[size_t(i)] / N,
          out.ict_face_mm += model_ict[size_t(i)] / N;
    out.median_model_mm = percentile(model_mean, 0.5), out.p95_model_mm = percentile(model_mean, 0.95);
  }
};

}  // namespace

bool face_evaluate_infer(const FaceData& d, FaceInfer& fi, const FaceFit* fit, const SketchSet& set,
                         FaceEvalResult& plain, FaceEvalResult& fitted, std::string& error) {
  const int N = set.count();
  MeshScore plain_score(d), fit_score(d);
  std::vector<float> x(size_t(geom::kSketchSize) * geom::kSketchSize);
  geom::Image sketch = geom::sketch_canvas();
  double ms = 0, fit_ms = 0;
  for (int e = 0; e < N; ++e) {
    set.image(e, x.data());
    for (size_t p = 0; p < x.size(); ++p) sketch.pixels[p] = x[p] > 0.5f ? geom::kInk : geom::kPaper;
    FaceInferResult r;
    FaceInferStages st;
    Timer t;
    if (!face_infer_staged(fi, sketch, false, r, st, nullptr, error))
      return error = "face_evaluate_infer: test sketch " + std::to_string(e) + ": " + error, false;
    ms += t.ms();
    plain_score.add(set.model(e), r.V);
    if (!fit) continue;
    t.reset();
    FaceFitReport rep;
    Eigen::MatrixXd U;
    if (!face_fit_drawing(fi, *fit, sketch, r, U, rep, error))
      return error = "face_evaluate_infer: test sketch " + std::to_string(e) + ": " + error, false;
    fit_ms += t.ms();
    fit_score.add(set.model(e), U);
  }
  plain_score.result("infer", N ? ms / N : 0, plain);
  if (fit) fit_score.result("infer+fit", N ? (ms + fit_ms) / N : 0, fitted);
  return true;
}

}  // namespace s2f::engine
