#include "engine/offline/face_probes.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>

#include "base/rng.h"
#include "engine/offline/run_util.h"

namespace s2f::engine {

namespace {

// Features of model m (variant v: its training draw; v < 0: its test draw).
using FeatureFn = std::function<bool(int m, int v, Eigen::VectorXf& x)>;

Eigen::MatrixXd vertices_of(const FaceData& d, int m) {
  std::vector<float> g(static_cast<size_t>(d.model.bilinear.n()));
  d.coords(m, g.data());
  return vertices_from_coords(g.data(), d.model.bilinear.n() / 3);
}

// Ridge regression of the mesh on `features` over the fresh training faces
// (`variants` draws each), scored on the new-face split. NaN features (a
// curve not drawn) read as their training mean.
bool probe(const FaceData& d, const std::vector<int>& train, int variants, const FeatureFn& features,
           const FaceProbeOptions& o, FaceProbe& out, std::string& error) {
  const long n = d.model.bilinear.n();
  const int F = int(train.size());
  Eigen::VectorXf x0;
  if (!features(train[0], 0, x0)) return error = "probe " + out.input + ": no features for the first face", false;
  const long m = x0.size();
  out.features = int(m);
  Eigen::MatrixXf X(long(F) * variants, m);
  std::atomic<bool> ok{true};
  parallel_for_each(F * variants, o.threads, [&](int r) {
    Eigen::VectorXf x;
    if (!features(train[size_t(r / variants)], r % variants, x) || x.size() != m) ok = false;
    else X.row(r) = x.transpose();
  });
  if (!ok) return error = "probe " + out.input + ": a training face's features failed", false;
  Eigen::VectorXf fill(m);
  for (long k = 0; k < m; ++k) {
    double s = 0, c = 0;
    for (long r = 0; r < X.rows(); ++r)
      if (!std::isnan(X(r, k))) s += X(r, k), c += 1;
    fill[k] = c > 0 ? float(s / c) : 0.0f;
  }
  auto centre = [&](auto&& row) {
    for (long k = 0; k < m; ++k) row[k] = std::isnan(row[k]) ? 0.0f : row[k] - fill[k];
  };
  for (long r = 0; r < X.rows(); ++r) centre(X.row(r));
  // Y per face: every draw of a face has its mesh, so X'Y sums the draws first.
  Eigen::MatrixXf Y(F, n);
  for (int i = 0; i < F; ++i) {
    Eigen::VectorXf g(n);
    d.coords(train[size_t(i)], g.data());
    Y.row(i) = g.transpose();
  }
  const Eigen::RowVectorXf y_mean = Y.colwise().mean();
  Y.rowwise() -= y_mean;
  Eigen::MatrixXf Xs = Eigen::MatrixXf::Zero(F, m);
  for (long r = 0; r < X.rows(); ++r) Xs.row(r / variants) += X.row(r);
  Eigen::MatrixXd A = (X.transpose() * X).cast<double>();
  A.diagonal().array() += o.ridge * std::max(1e-12, A.trace() / double(m));
  // A^-1 (Xs' Y) as (A^-1 Xs') Y: the solve takes the faces' few columns, not the mesh's coordinates.
  const Eigen::MatrixXf S = A.ldlt().solve(Xs.transpose().cast<double>()).cast<float>();
  const Eigen::MatrixXf K = S * Y;
  const std::vector<int>& test = d.test_new;
  std::vector<Eigen::VectorXf> xt(test.size());
  for (size_t i = 0; i < test.size() && ok; ++i) {
    if (!features(test[i], -1, xt[i]) || xt[i].size() != m) ok = false;
    else {
      Eigen::RowVectorXf row = xt[i].transpose();
      centre(row);
      xt[i] = row.transpose();
    }
  }
  if (!ok) return error = "probe " + out.input + ": a test face's features failed", false;
  face_score(d, test, [&](int i, Eigen::VectorXf& p) { p = y_mean.transpose() + K.transpose() * xt[size_t(i)]; },
             o.threads, out.result);
  out.result.name = out.input + " (" + out.lines + ")";
  return true;
}

}  // namespace

bool face_probes(const FaceData& d, const FaceProbeOptions& o, std::vector<FaceProbe>& out, std::string& error) {
  out.clear();
  std::vector<int> train;
  for (int m : d.train)
    if (d.is_fresh(m)) train.push_back(m);
  if (train.empty() || d.test_new.empty())
    return error = "face_probes: needs fresh training faces and the new-face split", false;
  std::vector<int> verts;
  for (const geom::CurveHandle& c : d.handles.curves) verts.insert(verts.end(), c.vertices.begin(), c.vertices.end());
  std::sort(verts.begin(), verts.end());
  verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
  const uint64_t test_seed = face_test_seed(o.seed);
  // The exact x, y of the handle vertices, and the same with 0.5 mm of noise per coordinate.
  for (double noise_cm : {0.0, 0.05}) {
    FaceProbe p;
    p.input = "handles_xy", p.lines = noise_cm > 0 ? "exact+0.5mm" : "exact";
    const FeatureFn f = [&](int m, int v, Eigen::VectorXf& x) {
      std::vector<float> g(static_cast<size_t>(d.model.bilinear.n()));
      d.coords(m, g.data());
      Rng rng(seed_mix(v < 0 ? test_seed : o.seed, seed_mix(uint64_t(m), uint64_t(v + 1))));
      x.resize(2 * long(verts.size()));
      for (size_t k = 0; k < verts.size(); ++k)
        for (int c = 0; c < 2; ++c)
          x[long(2 * k) + c] = g[size_t(3 * verts[k] + c)] + float(noise_cm > 0 ? noise_cm * rng.normal() : 0.0);
      return true;
    };
    if (!probe(d, train, noise_cm > 0 ? o.variants : 1, f, o, p, error)) return false;
    out.push_back(p);
  }
  // The labelled lines render draws, as samples and as the shape code.
  for (const char* input : {"curve_samples", "shape_code"})
    for (bool augment : {false, true}) {
      FaceProbe p;
      p.input = input, p.lines = augment ? "augmented" : "clean";
      const bool samples = p.input == "curve_samples";
      const FeatureFn f = [&, samples, augment](int m, int v, Eigen::VectorXf& x) {
        geom::SketchOptions so;
        so.augment = augment;
        so.conventions = augment && v >= 0;  // training draws vary the conventions, as the networks' do
        so.seed = seed_mix(v < 0 ? test_seed : o.seed, seed_mix(uint64_t(m), uint64_t(v + 1)));
        geom::SketchLines lines;
        std::string err;
        if (!geom::sketch_lines(d.render, vertices_of(d, m), so, lines, err)) return false;
        if (samples) {
          Eigen::VectorXf present;
          if (!geom::shape_samples(d.handles, lines, x, present, err)) return false;
          for (long k = 0; k < x.size(); ++k)
            if (!(present[k] > 0)) x[k] = NAN;
          return true;
        }
        geom::ShapeFitResult fit;
        if (geom::shape_code_fit(d.shape, lines, fit, err)) x = fit.code;
        else x = Eigen::VectorXf::Constant(geom::kShapeCodeSize, NAN);
        return true;
      };
      if (!probe(d, train, augment ? o.variants : 1, f, o, p, error)) return false;
      out.push_back(p);
    }
  return true;
}

}  // namespace s2f::engine
