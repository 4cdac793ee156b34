#include "geom/sketch/shape_code.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "geom/sketch/render_sketch.h"

namespace s2f::geom {

int shape_sample_count(const CurveHandles& handles, int h) {
  const CurveHandle& c = handles.curves[size_t(h)];
  if (c.kind == CurveKind::wrinkle) return 0;
  return c.kind == CurveKind::silhouette ? kShapeSamplesSilhouette : kShapeSamplesFeature;
}

int shape_sample_total(const CurveHandles& handles) {
  int t = 0;
  for (size_t h = 0; h < handles.curves.size(); ++h) t += shape_sample_count(handles, int(h));
  return t;
}

namespace {

bool is_ear(const CurveHandles& handles, int h) {
  const std::string& n = handles.curves[size_t(h)].name;
  return n.rfind("ear_", 0) == 0;
}

// Puts a curve in the canonical direction (see the header).
Eigen::MatrixX2d canonical(const Eigen::MatrixX2d& P, bool closed, bool top_down) {
  const long n = P.rows();
  if (n < 2) return P;
  if (!closed) {
    const bool flip = top_down ? P(0, 1) > P(n - 1, 1) : P(0, 0) > P(n - 1, 0);
    return flip ? Eigen::MatrixX2d(P.colwise().reverse()) : P;
  }
  // Signed area in canvas coordinates (rows down): counter-clockwise on screen is negative.
  double area = 0;
  for (long i = 0; i < n; ++i) {
    const long j = (i + 1) % n;
    area += P(i, 0) * P(j, 1) - P(j, 0) * P(i, 1);
  }
  Eigen::MatrixX2d Q = area > 0 ? Eigen::MatrixX2d(P.colwise().reverse()) : P;
  Eigen::Index top;
  Q.col(1).minCoeff(&top);
  Eigen::MatrixX2d R(n, 2);
  for (long i = 0; i < n; ++i) R.row(i) = Q.row((top + i) % n);
  return R;
}

// k points by arc length: open curves from first to last point inclusive,
// closed ones starting at the first point, spaced length / k.
void resample(const Eigen::MatrixX2d& P, bool closed, int k, float* out) {
  const long n = P.rows();
  const long segs = closed ? n : n - 1;
  std::vector<double> s(size_t(segs + 1), 0.0);
  for (long i = 0; i < segs; ++i)
    s[size_t(i + 1)] = s[size_t(i)] + (P.row((i + 1) % n) - P.row(i)).norm();
  const double total = s.back();
  long seg = 0;
  for (int j = 0; j < k; ++j) {
    const double target = total * (closed ? double(j) / k : (k > 1 ? double(j) / (k - 1) : 0.0));
    while (seg < segs - 1 && s[size_t(seg + 1)] < target) ++seg;
    const double len = s[size_t(seg + 1)] - s[size_t(seg)];
    const double t = len > 0 ? std::clamp((target - s[size_t(seg)]) / len, 0.0, 1.0) : 0.0;
    const Eigen::RowVector2d q = (1 - t) * P.row(seg) + t * P.row((seg + 1) % n);
    out[2 * j] = float(q(0));
    out[2 * j + 1] = float(q(1));
  }
}

}  // namespace

bool shape_samples(const CurveHandles& handles, const SketchLines& lines, Eigen::VectorXf& samples,
                   Eigen::VectorXf& present, std::string& error) {
  const int H = int(handles.curves.size());
  const int total = shape_sample_total(handles);
  samples = Eigen::VectorXf::Zero(2 * total);
  present = Eigen::VectorXf::Zero(2 * total);
  std::vector<std::vector<const SketchCurve*>> per(static_cast<size_t>(H));
  for (const SketchCurve& c : lines) {
    if (c.handle < 0) continue;
    if (c.handle >= H) {
      error = "shape samples: curve labelled with handle " + std::to_string(c.handle) + ", only " +
              std::to_string(H) + " exist";
      return false;
    }
    if (!c.points.allFinite()) {
      error = "shape samples: curve " + handles.curves[size_t(c.handle)].name +
              " has non-finite points";
      return false;
    }
    per[size_t(c.handle)].push_back(&c);
  }
  int offset = 0;
  for (int h = 0; h < H; ++h) {
    const int k = shape_sample_count(handles, h);
    if (k == 0) continue;
    long n = 0;
    for (const SketchCurve* c : per[size_t(h)]) n += c->points.rows();
    if (n >= 2) {
      Eigen::MatrixX2d P(n, 2);
      long r = 0;
      bool closed = per[size_t(h)].size() == 1 && per[size_t(h)][0]->closed;
      for (const SketchCurve* c : per[size_t(h)]) {
        P.middleRows(r, c->points.rows()) = c->points;
        r += c->points.rows();
      }
      // A silhouette with a piece missing is still sampled as a loop.
      if (handles.curves[size_t(h)].closed) closed = true;
      resample(canonical(P, closed, is_ear(handles, h)), closed, k, samples.data() + 2 * offset);
      present.segment(2 * offset, 2 * k).setOnes();
    }
    offset += k;
  }
  return true;
}

void shape_model_prepare(ShapeModel& m) {
  const BilinearModel& b = m.bilinear;
  const long n = b.n();
  const int r1 = b.r_id(), r2 = b.r_ex();
  m.u_mean = b.mode_id.colwise().mean().transpose().cast<float>();
  m.v_mean = b.mode_ex.colwise().mean().transpose().cast<float>();
  // core(k, a + r1 * c) = C(k, a, c).
  m.core_by_v.resize(n * r1, r2);  // row k * r1 + a: C(k, a, :)
  m.core_by_u.resize(n * r2, r1);  // row k * r2 + c: C(k, :, c)
  for (long k = 0; k < n; ++k)
    for (int a = 0; a < r1; ++a)
      for (int c = 0; c < r2; ++c) {
        const float x = b.core(k, a + long(r1) * c);
        m.core_by_v(k * r1 + a, c) = x;
        m.core_by_u(k * r2 + c, a) = x;
      }
}

namespace {

bool database_samples(const FaceDatabase& db, const CurveHandles& handles, std::vector<float>& T,
                      long& n, std::string& error) {
  if (db.n_rows <= 0 || db.n_expressions <= 0 || db.n_coords != 3L * handles.n_vertices ||
      db.vertices.size() != size_t(db.n_rows) * db.n_expressions * db.n_coords) {
    error = "shape model: database is empty or not on the handles' template";
    return false;
  }
  n = 2L * shape_sample_total(handles);
  T.assign(size_t(db.n_rows) * db.n_expressions * n, 0.0f);
  Eigen::MatrixXd V(handles.n_vertices, 3);
  for (int i = 0; i < db.n_rows; ++i)
    for (int e = 0; e < db.n_expressions; ++e) {
      const float* m = db.mesh(i, e);
      for (int v = 0; v < handles.n_vertices; ++v)
        for (int j = 0; j < 3; ++j) V(v, j) = m[3 * v + j];
      SketchLines lines;
      Eigen::VectorXf s, present;
      if (!sketch_handle_lines(handles, V, lines, error) ||
          !shape_samples(handles, lines, s, present, error)) {
        error =
            "shape model: mesh (" + std::to_string(i) + ", " + std::to_string(e) + "): " + error;
        return false;
      }
      std::copy(s.data(), s.data() + n, T.begin() + (long(i) * db.n_expressions + e) * n);
    }
  return true;
}

}  // namespace

bool shape_model_from_modes(const FaceDatabase& db, const CurveHandles& handles,
                            const Eigen::MatrixXd& mode_id, const Eigen::MatrixXd& mode_ex,
                            ShapeModel& model, std::string& error, int threads) {
  std::vector<float> T;
  long n = 0;
  if (!database_samples(db, handles, T, n, error)) return false;
  if (mode_id.rows() != db.n_rows || mode_ex.rows() != db.n_expressions) {
    error = "shape model: mode matrices do not match the database's size";
    return false;
  }
  TensorView view{T.data(), n, db.n_rows, db.n_expressions};
  ShapeModel m;
  m.handles = handles;
  m.bilinear.mode_id = mode_id;
  m.bilinear.mode_ex = mode_ex;
  m.bilinear.core = bilinear_core(view, mode_id, mode_ex, threads);
  shape_model_prepare(m);
  model = std::move(m);
  return true;
}

bool shape_model_build(const FaceDatabase& db, const CurveHandles& handles, ShapeModel& model,
                       std::string& error, int r_id, int r_ex, int threads) {
  std::vector<float> T;
  long n = 0;
  if (!database_samples(db, handles, T, n, error)) return false;
  if (r_id < 1 || r_ex < 1 || r_id > db.n_rows || r_ex > db.n_expressions) {
    error = "shape model: ranks " + std::to_string(r_id) + " x " + std::to_string(r_ex) +
            " do not fit a " + std::to_string(db.n_rows) + " x " +
            std::to_string(db.n_expressions) + " database";
    return false;
  }
  TensorView view{T.data(), n, db.n_rows, db.n_expressions};
  Eigen::MatrixXd mode_id, mode_ex;
  hosvd_modes(view, r_id, r_ex, mode_id, mode_ex, threads);
  ShapeModel m;
  m.handles = handles;
  m.bilinear.mode_id = mode_id;
  m.bilinear.mode_ex = mode_ex;
  m.bilinear.core = bilinear_core(view, mode_id, mode_ex, threads);
  shape_model_prepare(m);
  model = std::move(m);
  return true;
}

bool write_shape_model(const std::string& path, const ShapeModel& model, std::string& error) {
  return write_bilinear(path, model.bilinear, error);
}

bool read_shape_model(const std::string& path, const CurveHandles& handles, ShapeModel& model,
                      std::string& error) {
  ShapeModel m;
  if (!read_bilinear(path, m.bilinear, error)) return false;
  if (m.bilinear.n() != 2L * shape_sample_total(handles)) {
    error = path + ": shape model has " + std::to_string(m.bilinear.n()) +
            " coordinates, these handles sample " + std::to_string(2 * shape_sample_total(handles));
    return false;
  }
  if (!m.bilinear.core.allFinite()) {
    error = path + ": shape model has non-finite entries";
    return false;
  }
  m.handles = handles;
  shape_model_prepare(m);
  model = std::move(m);
  return true;
}

Eigen::VectorXf shape_code_eval(const ShapeModel& model, const Eigen::VectorXf& code) {
  const int r1 = model.bilinear.r_id(), r2 = model.bilinear.r_ex();
  return bilinear_eval(model.bilinear, code.head(r1), code.segment(r1, r2));
}

bool shape_code_fit(const ShapeModel& model, const SketchLines& lines, ShapeFitResult& result,
                    std::string& error, int iterations, double lambda) {
  Eigen::VectorXf t, present;
  if (!shape_samples(model.handles, lines, t, present, error)) return false;
  const long n = model.bilinear.n();
  const int r1 = model.bilinear.r_id(), r2 = model.bilinear.r_ex();
  if (n == 0 || model.core_by_v.rows() != n * r1) {
    error = "shape fit: model not prepared";
    return false;
  }
  const long m = long(present.sum() + 0.5f);
  if (m == 0) {
    error = "shape fit: the sketch has no silhouette or feature line";
    return false;
  }
  int curves = 0;
  {
    std::vector<char> seen(model.handles.curves.size(), 0);
    for (const SketchCurve& c : lines)
      if (c.handle >= 0 && !seen[size_t(c.handle)] &&
          model.handles.curves[size_t(c.handle)].kind != CurveKind::wrinkle) {
        seen[size_t(c.handle)] = 1;
        ++curves;
      }
  }
  // Missing coordinates are weighted out (mask), so every product keeps the
  // full, contiguous layout.
  const Eigen::VectorXf& w = present;
  Eigen::VectorXf u = model.u_mean, v = model.v_mean;
  using RowMat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMat M(n, r1), K(n, r2);
  for (int it = 0; it < iterations; ++it) {
    // u-step: M = C x3 v (n by r1), masked rows.
    Eigen::Map<Eigen::VectorXf>(M.data(), n * r1).noalias() = model.core_by_v * v;
    M.array().colwise() *= w.array();
    Eigen::MatrixXf N = Eigen::MatrixXf::Zero(r1, r1);
    N.selfadjointView<Eigen::Lower>().rankUpdate(M.transpose());
    float reg = float(lambda) * N.diagonal().mean();
    N.diagonal().array() += reg;
    Eigen::VectorXf rhs = M.transpose() * t + reg * model.u_mean;
    u = N.selfadjointView<Eigen::Lower>().ldlt().solve(rhs);
    // v-step: K = C x2 u (n by r2).
    Eigen::Map<Eigen::VectorXf>(K.data(), n * r2).noalias() = model.core_by_u * u;
    K.array().colwise() *= w.array();
    Eigen::MatrixXf Nv = Eigen::MatrixXf::Zero(r2, r2);
    Nv.selfadjointView<Eigen::Lower>().rankUpdate(K.transpose());
    reg = float(lambda) * Nv.diagonal().mean();
    Nv.diagonal().array() += reg;
    rhs = K.transpose() * t + reg * model.v_mean;
    v = Nv.selfadjointView<Eigen::Lower>().ldlt().solve(rhs);
  }
  // Fix the scale (and sign) shared between u and v.
  const float vn = v.norm(), vm = model.v_mean.norm();
  if (vn > 0 && vm > 0) {
    float s = vn / vm;
    if (v.dot(model.v_mean) < 0) s = -s;
    v /= s;
    u *= s;
  }
  result.code.resize(r1 + r2);
  result.code << u, v;
  if (!result.code.allFinite()) {
    error = "shape fit: did not converge (non-finite code)";
    return false;
  }
  Eigen::Map<Eigen::VectorXf>(K.data(), n * r2).noalias() = model.core_by_u * u;
  const Eigen::VectorXf fitted = K * v;
  const Eigen::VectorXf d = (fitted - t).cwiseProduct(w);
  result.rms_pixels = std::sqrt(double(d.squaredNorm()) / (double(m) / 2));
  result.curves_present = curves;
  return true;
}

}  // namespace s2f::geom
