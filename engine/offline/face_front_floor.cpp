#include "engine/offline/face_front_floor.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "base/rng.h"
#include "base/timer.h"
#include "engine/offline/face_data.h"
#include "engine/offline/face_eval.h"
#include "engine/offline/face_sets.h"
#include "engine/offline/run_util.h"
#include "geom/face/exaggerate.h"
#include "geom/face/face_sample.h"
#include "geom/face/ict_model.h"
#include "geom/face/linear_face_model.h"
#include "geom/sketch/curve_handles.h"
#include "geom/sketch/rasterize_sketch.h"

namespace s2f::engine {

const char* front_seen_name(FrontSeen s) {
  switch (s) {
    case FrontSeen::curves: return "curves";
    case FrontSeen::handles: return "handles";
    case FrontSeen::all: return "all";
  }
  return "?";
}

namespace {

constexpr int kSeenKinds = 3;
constexpr uint64_t kNoiseStream = 0xf207f1002ull;

// One number seen: nx x + ny y of one vertex (cm).
struct Probe {
  int vertex;
  double nx, ny;
};

// Across each handle curve of V (#T by 3) at each of its vertices, along
// the projected curve's normal there (geom::curve_handle_normal).
std::vector<Probe> curve_probes(const geom::CurveHandles& h, const Eigen::MatrixXd& V) {
  std::vector<Probe> out;
  for (const geom::CurveHandle& c : h.curves)
    for (int i = 0; i < int(c.vertices.size()); ++i) {
      const Eigen::Vector2d n = geom::curve_handle_normal(c, V, i);
      if (n.isZero()) continue;  // no direction: says nothing across
      out.push_back({c.vertices[size_t(i)], n.x(), n.y()});
    }
  return out;
}

std::vector<Probe> xy_probes(const std::vector<int>& vertices) {
  std::vector<Probe> out;
  for (int v : vertices) out.push_back({v, 1, 0}), out.push_back({v, 0, 1});
  return out;
}

// The probes' rows of the linear face: A (probes by k) and the mean's part a0.
void probe_rows(const geom::LinearFaceModel& m, const std::vector<Probe>& p, Eigen::MatrixXd& A,
                Eigen::VectorXd& a0) {
  A.resize(long(p.size()), m.k());
  a0.resize(long(p.size()));
  for (size_t i = 0; i < p.size(); ++i) {
    const long x = 3L * p[i].vertex, y = x + 1;
    A.row(long(i)) = (p[i].nx * m.basis.row(x).cast<double>() + p[i].ny * m.basis.row(y).cast<double>());
    a0[long(i)] = p[i].nx * m.mean[x] + p[i].ny * m.mean[y];
  }
}

// What one face shows through one kind of probes: the Gram matrix A'A, A'
// times the noiseless observation's offset from the mean face, and A' times
// a standard normal vector (the noise at sigma = 1 cm).
// The Gram matrix is shared by every face for the fixed probes, the face's own
// for the curves'.
struct Seen {
  const Eigen::MatrixXd* shared_G = nullptr;
  Eigen::MatrixXd own_G;
  Eigen::VectorXd u_true, u_noise;
  const Eigen::MatrixXd& G() const { return shared_G ? *shared_G : own_G; }
};

Seen see(const Eigen::MatrixXd& A, const Eigen::VectorXd& a0, const std::vector<Probe>& p, const Eigen::MatrixXd& V,
         const Eigen::MatrixXd* G, uint64_t noise_seed) {
  Seen s;
  Eigen::VectorXd t(long(p.size())), z(long(p.size()));
  Rng rng(noise_seed);
  for (size_t i = 0; i < p.size(); ++i) {
    t[long(i)] = p[i].nx * V(p[i].vertex, 0) + p[i].ny * V(p[i].vertex, 1) - a0[long(i)];
    z[long(i)] = rng.normal();
  }
  s.shared_G = G;
  if (!G) s.own_G = A.transpose() * A;
  s.u_true = A.transpose() * t;
  s.u_noise = A.transpose() * z;
  return s;
}

// The posterior mean of the weights (identity, expression) seen with noise
// sigma (cm); with the expression given, of the identity alone.
Eigen::VectorXd read_weights(const Seen& s, int n_id, const Eigen::VectorXd& expression, bool given, double sigma,
                             double blendshape_sd) {
  const Eigen::MatrixXd& G = s.G();
  const long k = G.rows(), n_ex = k - n_id;
  const double s2 = sigma * sigma;
  Eigen::VectorXd w(k);
  if (given) {
    Eigen::MatrixXd M = G.topLeftCorner(n_id, n_id);
    M.diagonal().array() += s2;
    const Eigen::VectorXd rhs = s.u_true.head(n_id) - G.topRightCorner(n_id, n_ex) * expression +
                                sigma * s.u_noise.head(n_id);
    w.head(n_id) = M.llt().solve(rhs);
    w.tail(n_ex) = expression;
    return w;
  }
  Eigen::MatrixXd M = G;
  M.diagonal().head(n_id).array() += s2;
  M.diagonal().tail(n_ex).array() += s2 / (blendshape_sd * blendshape_sd);
  return M.llt().solve(s.u_true + sigma * s.u_noise);
}

struct FaceErrors {
  std::vector<double> mm, plane, depth, sq;
};

// Per face: the faces of weights W (k by faces, float) against `truth`
// (faces x 3 n_ict coordinates), over vertices 0..n_ict-1 in ICT mm.
FaceErrors face_errors(const geom::LinearFaceModel& m, const Eigen::MatrixXf& W, const std::vector<float>& truth,
                       long n_ict, int threads) {
  const int faces = int(W.cols()), k = m.k(), rows = int(3 * n_ict), block = 128;
  FaceErrors e;
  e.mm.assign(size_t(faces), 0), e.plane = e.depth = e.sq = e.mm;
  Eigen::MatrixXf R(rows, block);
  for (int f0 = 0; f0 < faces; f0 += block) {
    const int cnt = std::min(block, faces - f0);
    gemm_colmajor(false, false, rows, cnt, k, m.basis.data(), int(m.basis.rows()), W.data() + size_t(f0) * size_t(k), k,
                  R.data(), threads);
    for (int j = 0; j < cnt; ++j) {
      const float* g = truth.data() + size_t(f0 + j) * size_t(rows);
      double d3 = 0, d2 = 0, dz = 0, s2 = 0;
      for (long i = 0; i < n_ict; ++i) {
        const double x = R(3 * i, j) + m.mean[3 * i] - g[3 * i], y = R(3 * i + 1, j) + m.mean[3 * i + 1] - g[3 * i + 1],
                     z = R(3 * i + 2, j) + m.mean[3 * i + 2] - g[3 * i + 2];
        const double q = x * x + y * y;
        d3 += std::sqrt(q + z * z), d2 += std::sqrt(q), dz += std::abs(z), s2 += q + z * z;
      }
      const size_t f = size_t(f0 + j);
      e.mm[f] = 10 * d3 / double(n_ict), e.plane[f] = 10 * d2 / double(n_ict);
      e.depth[f] = 10 * dz / double(n_ict), e.sq[f] = 100 * s2 / double(n_ict);
    }
  }
  return e;
}

double mean_where(const std::vector<double>& x, const std::vector<char>* keep) {
  double s = 0;
  long n = 0;
  for (size_t i = 0; i < x.size(); ++i)
    if (!keep || (*keep)[i]) s += x[i], ++n;
  return n ? s / double(n) : 0;
}

}  // namespace

bool face_front_floor(const FrontFloorOptions& o, FrontFloorReport& r, std::string& error,
                      const std::function<void(const std::string&)>& progress) {
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  const Timer t0;
  r = FrontFloorReport{};
  auto bad = [&](const std::string& why) {
    r.bad_options = true;
    error = "face_front_floor: " + why;
    return false;
  };
  if (o.faces < 1 && o.faces_json.empty()) return bad("need a face");
  if (o.noise_px.empty()) return bad("no noise levels");
  for (double s : o.noise_px)
    if (!(s > 0 && s <= 1000)) return bad("noise levels must lie in (0, 1000] px");
  if (!(o.blendshape_sd > 0 && o.blendshape_sd <= 100)) return bad("the blendshape prior's spread must lie in (0, 100]");
  FaceSet set;  // a set's own faults are found before the ICT data loads
  if (!o.faces_json.empty() && !face_set_read(o.faces_json, set, error)) return false;
  std::string dir;
  geom::IctModel ict;
  if (!geom::ict_locate(o.ict_dir, dir, error) || !geom::ict_load(dir, ict, error)) return false;
  geom::CurveHandles handles;
  if (!geom::read_curve_handles(o.handles_path, geom::ict_template_faces(ict), handles, error)) return false;
  for (const std::string& name : o.leave_out) {
    const int i = handles.find(name);
    if (i < 0) return bad("no handle curve called '" + name + "'");
    handles.curves.erase(handles.curves.begin() + i);
  }
  if (handles.curves.empty()) return bad("every handle curve left out");
  geom::ExaggerateData ex;
  if (!geom::face_sample_exaggeration(ict, ex, error)) return false;
  const geom::LinearFaceModel m = geom::linear_face_from_ict(ict);
  const long n_ict = std::min<long>(m.n() / 3, kIctFaceVertices);
  std::vector<geom::FaceSample> samples;
  if (!o.faces_json.empty()) {
    if (set.n_identity != ict.n_identity || set.n_expression != ict.n_expression)
      return error = o.faces_json + ": its weights do not match the ICT data's model", false;
    for (const FaceSetFace& f : set.faces) samples.push_back(f.sample);
  } else {
    const geom::FaceSampleSpec spec = new_face_spec();
    for (int f = 0; f < o.faces; ++f) samples.push_back(geom::face_sample(ict, spec, f));
  }
  const int k = m.k(), n_id = m.n_identity, faces = int(samples.size());
  if (!faces) return error = o.faces_json + ": no faces", false;

  // The fixed probes' rows: handles' x, y and every face vertex's.
  std::vector<int> face_vertices(static_cast<size_t>(n_ict));
  for (long i = 0; i < n_ict; ++i) face_vertices[size_t(i)] = int(i);
  const std::vector<Probe> fixed[2] = {xy_probes(geom::curve_handle_vertices(handles)), xy_probes(face_vertices)};
  Eigen::MatrixXd A_fixed[2], G_fixed[2];
  Eigen::VectorXd a0_fixed[2];
  for (int i = 0; i < 2; ++i) {
    probe_rows(m, fixed[i], A_fixed[i], a0_fixed[i]);
    G_fixed[i] = A_fixed[i].transpose() * A_fixed[i];
  }
  r.observations[1] = int(fixed[0].size()), r.observations[2] = int(fixed[1].size());

  say("reading " + std::to_string(faces) + " new faces through " + std::to_string(o.noise_px.size()) +
      " noise levels");
  const size_t n_noise = o.noise_px.size(), configs = kSeenKinds * 2 * n_noise;
  std::vector<Eigen::MatrixXf> W(configs, Eigen::MatrixXf(k, faces));
  std::vector<float> truth(size_t(faces) * size_t(3 * n_ict));
  std::vector<char> in_space(size_t(faces), 0), finite(size_t(faces), 1);
  std::vector<int> curve_count(size_t(faces), 0);
  parallel_for_each(faces, o.threads, [&](int f) {
    const geom::FaceSample& s = samples[size_t(f)];
    const Eigen::MatrixXd V = geom::face_sample_mesh(ict, &ex, s);
    in_space[size_t(f)] = s.sigma == 1.0 && s.exaggeration == 1.0;
    float* dst = truth.data() + size_t(f) * size_t(3 * n_ict);
    for (long v = 0; v < n_ict; ++v)
      for (int c = 0; c < 3; ++c) {
        dst[3 * v + c] = float(V(v, c));
        if (!std::isfinite(dst[3 * v + c])) finite[size_t(f)] = 0;
      }
    const std::vector<Probe> across = curve_probes(handles, V);
    curve_count[size_t(f)] = int(across.size());
    Eigen::MatrixXd A;
    Eigen::VectorXd a0;
    probe_rows(m, across, A, a0);
    for (int kind = 0; kind < kSeenKinds; ++kind) {
      const uint64_t seed = seed_mix(seed_mix(kNoiseStream, uint64_t(kind)), uint64_t(f));
      const Seen seen = kind == 0 ? see(A, a0, across, V, nullptr, seed)
                                  : see(A_fixed[kind - 1], a0_fixed[kind - 1], fixed[kind - 1], V,
                                        &G_fixed[kind - 1], seed);
      for (int given = 0; given < 2; ++given)
        for (size_t q = 0; q < n_noise; ++q) {
          const double sigma = o.noise_px[q] / geom::kSketchPixelsPerCm;
          const Eigen::VectorXd w = read_weights(seen, n_id, s.expression, given == 0, sigma, o.blendshape_sd);
          W[(size_t(kind) * 2 + size_t(given)) * n_noise + q].col(f) = w.cast<float>();
        }
    }
  });
  for (int f = 0; f < faces; ++f)
    if (!finite[size_t(f)]) return error = "face_front_floor: new face " + std::to_string(f) + " came out non-finite", false;
  r.faces = faces;
  r.in_space = int(std::count(in_space.begin(), in_space.end(), 1));
  r.observations[0] = curve_count[0];

  say("scoring");
  const FaceErrors mean_face = face_errors(m, Eigen::MatrixXf::Zero(k, faces), truth, n_ict, o.threads);
  r.mean_face_mm = mean_where(mean_face.mm, nullptr);
  r.mean_face_in_space_mm = mean_where(mean_face.mm, &in_space);
  for (int kind = 0; kind < kSeenKinds; ++kind)
    for (int given = 0; given < 2; ++given)
      for (size_t q = 0; q < n_noise; ++q) {
        const FaceErrors e = face_errors(m, W[(size_t(kind) * 2 + size_t(given)) * n_noise + q], truth, n_ict, o.threads);
        FrontFloorRow row;
        row.seen = FrontSeen(kind), row.expression_given = given == 0, row.noise_px = o.noise_px[q];
        row.mm = mean_where(e.mm, nullptr), row.plane_mm = mean_where(e.plane, nullptr);
        row.depth_mm = mean_where(e.depth, nullptr);
        row.in_space_mm = mean_where(e.mm, &in_space), row.in_space_rms_mm = std::sqrt(mean_where(e.sq, &in_space));
        r.rows.push_back(row);
      }
  r.seconds = t0.seconds();
  return true;
}

}  // namespace s2f::engine
