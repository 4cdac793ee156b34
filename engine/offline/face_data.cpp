#include "engine/offline/face_data.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>

#include "engine/face_infer.h"
#include "engine/offline/db_build.h"
#include "engine/offline/run_util.h"
#include "geom/deform/region.h"
#include "geom/face/ict_model.h"
#include "base/rng.h"
#include "nn/train/gemm.h"

namespace s2f::engine {

FaceMetric face_metric(const Eigen::MatrixXd& V, const geom::CurveHandles& handles) {
  FaceMetric m;
  const int s = handles.find("silhouette");
  m.face_region.assign(size_t(V.rows()), 0);
  if (s < 0) return m;
  const std::vector<int>& sv = handles.curves[size_t(s)].vertices;
  Eigen::MatrixXd P(long(sv.size()), 2);
  double ymin = 1e30, ymax = -1e30, zmean = 0;
  for (size_t i = 0; i < sv.size(); ++i) {
    P.row(long(i)) << V(sv[i], 0), V(sv[i], 1);
    ymin = std::min(ymin, V(sv[i], 1)), ymax = std::max(ymax, V(sv[i], 1));
    zmean += V(sv[i], 2) / double(sv.size());
  }
  m.face_height_cm = ymax - ymin;
  m.mm_per_unit = m.face_height_cm > 0 ? 200.0 / m.face_height_cm : 10;
  for (long v = 0; v < V.rows(); ++v)
    if (V(v, 2) >= zmean && geom::point_in_polygon(P, V(v, 0), V(v, 1))) m.face_region[size_t(v)] = 1, ++m.region_count;
  return m;
}

void FaceData::coords(int m, float* out) const {
  const long n = model.bilinear.n();
  if (is_pack(m)) {
    std::copy(pack.mesh(row(m), expression(m)), pack.mesh(row(m), expression(m)) + n, out);
    return;
  }
  if (is_fresh(m)) {
    const float* g = fresh.data() + size_t(m - n_grid) * size_t(n);
    std::copy(g, g + n, out);
    return;
  }
  if (interpolated.empty()) {  // not cached: one product
    const Eigen::VectorXf g = geom::bilinear_eval(model.bilinear, U.row(m).transpose(), W.row(m).transpose());
    std::copy(g.data(), g.data() + n, out);
    return;
  }
  const float* g = interpolated.data() + size_t(m - n_pack) * size_t(n);
  std::copy(g, g + n, out);
}

uint64_t fresh_train_stream(uint64_t data_seed) { return seed_mix(data_seed, 0xf2e5f2e5ull); }

geom::FaceSampleSpec new_face_spec() {
  geom::FaceSampleSpec s;
  s.seed = kNewFaceStream;
  s.recipe_fraction = 0;
  s.max_blendshapes = 3;
  return s;
}

// Faces [0, count) of stream `spec` as template coordinates (n_coords each).
bool make_fresh_faces(const geom::FaceSampleSpec& spec, int count, const geom::IctModel& ict,
                      const geom::ExaggerateData& ex, int threads, float* out, long n_coords) {
  std::atomic<bool> finite{true};
  parallel_for_each(count, threads, [&](int i) {
    const Eigen::MatrixXd V = geom::face_sample_mesh(ict, &ex, geom::face_sample(ict, spec, i));
    float* dst = out + size_t(i) * size_t(n_coords);
    for (long v = 0; v < n_coords / 3; ++v)
      for (int k = 0; k < 3; ++k) {
        dst[3 * v + k] = float(V(v, k));
        if (!std::isfinite(dst[3 * v + k])) finite = false;
      }
  });
  return finite;
}

namespace {

// Adds the fresh faces (training stream, then the new-face split) after the
// database's models, with the codes that fit them best as their targets.
bool face_data_add_fresh(const FaceDataOptions& o, FaceData& d, std::string& error) {
  const int n_train = std::max(0, o.fresh_train), n_new = std::max(0, o.new_faces);
  if (n_train + n_new == 0) return true;
  auto say = [&](const std::string& s) {
    if (o.progress) o.progress(s, true);
  };
  geom::IctModel ict;
  std::string dir;
  if (!geom::ict_locate(o.ict_dir, dir, error) || !geom::ict_load(dir, ict, error)) return false;
  geom::ExaggerateData ex;
  if (!geom::face_sample_exaggeration(ict, ex, error)) return false;
  d.render.jaw = geom::jaw_landmarks(ict.landmarks68);  // for the jaw_outline convention
  const geom::BilinearModel& bm = d.model.bilinear;
  const long n = bm.n();
  say("making " + std::to_string(n_train) + " fresh training faces and " + std::to_string(n_new) + " new faces");
  d.fresh.assign(size_t(n_train + n_new) * size_t(n), 0.f);
  geom::FaceSampleSpec train_spec;
  train_spec.seed = fresh_train_stream(d.seed);
  if (!make_fresh_faces(train_spec, n_train, ict, ex, o.threads, d.fresh.data(), n) ||
      !make_fresh_faces(new_face_spec(), n_new, ict, ex, o.threads, d.fresh.data() + size_t(n_train) * size_t(n), n))
    return error = "face_data_load: a fresh face came out non-finite", false;
  const int first = d.n_models;
  d.n_models += n_train + n_new;
  d.U.conservativeResize(d.n_models, bm.r_id());
  d.W.conservativeResize(d.n_models, bm.r_ex());
  std::vector<int> fresh(size_t(n_train + n_new));
  for (size_t i = 0; i < fresh.size(); ++i) fresh[i] = first + int(i);
  say("fitting the fresh faces' codes");
  VertexLoss vl;
  if (!vertex_loss_build(d, fresh, o.threads, vl, error)) return false;
  const Eigen::VectorXf u0 = bm.mode_id.colwise().mean().transpose().cast<float>();
  const Eigen::VectorXf v0 = bm.mode_ex.row(0).transpose().cast<float>();  // the neutral expression
  parallel_for_each(int(fresh.size()), o.threads, [&](int i) {
    Eigen::VectorXf u = u0, v = v0;
    geom::bilinear_fit_gram(vl.M, vl.B.col(fresh[size_t(i)]), 8, u, v);
    d.U.row(fresh[size_t(i)]) = u.transpose(), d.W.row(fresh[size_t(i)]) = v.transpose();
  });
  d.train.insert(d.train.end(), fresh.begin(), fresh.begin() + n_train);
  d.test_new.assign(fresh.begin() + n_train, fresh.end());
  return true;
}

}  // namespace

bool face_data_load(const FaceDataOptions& o, FaceData& d, std::string& error) {
  auto say = [&](const std::string& s) {
    if (o.progress) o.progress(s, true);
  };
  if (!(o.test_fraction > 0 && o.test_fraction < 1)) {
    error = "face_data_load: test fraction must be in (0, 1)";
    return false;
  }
  if (!face_model_load(o.model_dir, d.model, error)) return false;
  const std::string hp = o.handles_path.empty() ? default_handles_path() : o.handles_path;
  if (!geom::read_curve_handles(hp, d.model.F, d.handles, error)) return false;
  if (!geom::read_shape_model(o.model_dir + "/shape_model.bin", d.handles, d.shape, error)) return false;
  if (!geom::render_sketch_precompute(d.model.V_template, d.model.F, d.handles, d.render, error)) return false;
  say("reading " + o.model_dir + "/meshes.pack");
  if (!geom::read_mesh_pack(o.model_dir + "/meshes.pack", d.pack, error)) return false;
  const geom::BilinearModel& bm = d.model.bilinear;
  if (d.pack.n_coords != bm.n() || d.pack.n_rows != bm.mode_id.rows() ||
      d.pack.n_expressions != bm.mode_ex.rows()) {
    error = "face_data_load: " + o.model_dir + ": meshes.pack does not match face_model.bin (rebuild with `db build`)";
    return false;
  }
  Eigen::MatrixXf Ui, Wi;
  if (!read_interpolated(o.model_dir + "/interpolated.bin", Ui, Wi, error)) return false;
  if (Ui.cols() != bm.r_id() || Wi.cols() != bm.r_ex() || Ui.rows() != Wi.rows()) {
    error = "face_data_load: interpolated.bin does not match face_model.bin";
    return false;
  }
  d.n_pack = int(d.pack.n_meshes());
  d.n_models = d.n_grid = d.n_pack + int(Ui.rows());
  d.U.resize(d.n_models, bm.r_id());
  d.W.resize(d.n_models, bm.r_ex());
  for (int m = 0; m < d.n_pack; ++m) {
    d.U.row(m) = bm.mode_id.row(d.row(m)).cast<float>();
    d.W.row(m) = bm.mode_ex.row(d.expression(m)).cast<float>();
  }
  d.U.bottomRows(Ui.rows()) = Ui;
  d.W.bottomRows(Wi.rows()) = Wi;
  if (o.cache_interpolated) {
    say("evaluating the " + std::to_string(Ui.rows()) + " interpolated faces");  // all at once: C Z is one product (Z: k by n_interp Kronecker codes)
    const long k = bm.core.cols();
    const int n_int = int(Ui.rows());
    d.interpolated.resize(size_t(n_int) * size_t(bm.n()));
    const int block = 512;
    Eigen::MatrixXf Z(k, block);
    for (int i0 = 0; i0 < n_int; i0 += block) {
      const int cnt = std::min(block, n_int - i0);
      for (int j = 0; j < cnt; ++j)
        for (int b = 0; b < bm.r_ex(); ++b)
          for (int a = 0; a < bm.r_id(); ++a) Z(a + bm.r_id() * b, j) = Ui(i0 + j, a) * Wi(i0 + j, b);
      gemm_colmajor(false, false, int(bm.n()), cnt, int(k), bm.core.data(), int(bm.n()), Z.data(), int(k),
                    d.interpolated.data() + size_t(i0) * size_t(bm.n()), o.threads);
    }
  }
  // Split by model: a seeded permutation, the first test_fraction held out.
  std::vector<int> perm(size_t(d.n_models));
  for (int i = 0; i < d.n_models; ++i) perm[size_t(i)] = i;
  Rng rng(seed_mix(o.seed, 0x5117));
  for (int i = d.n_models - 1; i > 0; --i) std::swap(perm[size_t(i)], perm[size_t(rng.uniform_int(i + 1))]);
  const int n_test = int(std::lround(o.test_fraction * d.n_models));
  d.test.assign(perm.begin(), perm.begin() + n_test);
  d.train.assign(perm.begin() + n_test, perm.end());
  std::sort(d.test.begin(), d.test.end());
  std::sort(d.train.begin(), d.train.end());
  if (!o.train_interpolated)
    d.train.erase(std::remove_if(d.train.begin(), d.train.end(), [&](int m) { return !d.is_pack(m); }), d.train.end());
  d.seed = o.seed;
  d.metric = face_metric(d.model.V_template, d.handles);
  d.vertex_weight = handle_vertex_weights(d.handles, d.model.V_template.rows(), o.handle_weight);
  return face_data_add_fresh(o, d, error);
}

Eigen::VectorXf handle_vertex_weights(const geom::CurveHandles& handles, long n_vertices, double handle_weight) {
  Eigen::VectorXf w = Eigen::VectorXf::Ones(n_vertices);
  for (const geom::CurveHandle& c : handles.curves)
    for (int v : c.vertices)
      if (v >= 0 && v < n_vertices) w[v] = float(handle_weight);
  return w;
}

bool vertex_loss_build(const FaceData& d, const std::vector<int>& models, int threads, VertexLoss& out,
                       std::string& error) {
  const Eigen::MatrixXf& C = d.model.bilinear.core;  // n by k
  const long n = C.rows(), k = C.cols();
  if (n != 3 * d.vertex_weight.size()) {
    error = "vertex_loss_build: core and template disagree on the vertex count";
    return false;
  }
  Eigen::VectorXf w3(n);
  for (long i = 0; i < n; ++i) w3[i] = d.vertex_weight[i / 3];
  out.weight_sum = double(d.vertex_weight.sum());
  const Eigen::MatrixXf WC = w3.asDiagonal() * C;
  out.M.resize(k, k);
  gemm_colmajor(true, false, int(k), int(k), int(n), WC.data(), int(n), C.data(), int(n), out.M.data(), threads);
  out.B = Eigen::MatrixXf::Zero(k, d.n_models);
  out.c = Eigen::VectorXf::Zero(d.n_models);
  out.ready.assign(size_t(d.n_models), 0);
  std::vector<int> pack;
  for (int m : models) {
    if (m < 0 || m >= d.n_models) return error = "vertex_loss_build: model index out of range", false;
    if (out.ready[size_t(m)]) continue;
    out.ready[size_t(m)] = 1;
    if (d.is_pack(m) || d.is_fresh(m)) {  // a mesh of its own
      pack.push_back(m);
      continue;
    }
    // Interpolated: g = Cz exactly, so b = Mz and c = z'Mz.
    Eigen::VectorXf z(k);
    for (int b = 0; b < d.W.cols(); ++b)
      for (int a = 0; a < d.U.cols(); ++a) z[a + d.U.cols() * b] = d.U(m, a) * d.W(m, b);
    out.B.col(m) = out.M * z;
    out.c[m] = z.dot(out.B.col(m));
  }
  // Pack meshes in blocks: b = C'Wg (one product per block).
  const int block = 256;
  Eigen::MatrixXf G(n, block), Bb(k, block);
  for (size_t i0 = 0; i0 < pack.size(); i0 += block) {
    const int cnt = int(std::min<size_t>(block, pack.size() - i0));
    for (int j = 0; j < cnt; ++j) {
      const int m = pack[i0 + size_t(j)];
      d.coords(m, G.col(j).data());
    }
    gemm_colmajor(true, false, int(k), cnt, int(n), WC.data(), int(n), G.data(), int(n), Bb.data(), threads);
    for (int j = 0; j < cnt; ++j) {
      const int m = pack[i0 + size_t(j)];
      out.B.col(m) = Bb.col(j);
      out.c[m] = float(double((G.col(j).array().square() * w3.array()).sum()));
    }
  }
  return true;
}

CodeMap code_map_build(const VertexLoss& vl, const Eigen::VectorXf& u_mean, const Eigen::VectorXf& v_mean) {
  const int ru = int(u_mean.size()), rv = int(v_mean.size()), k = ru * rv;
  const double norm = 100.0 / vl.weight_sum;
  // dz/du = I (x) v_mean, dz/dv = u_mean (x) I: the linearised vertex loss at the mean.
  Eigen::MatrixXd Ju = Eigen::MatrixXd::Zero(k, ru), Jv = Eigen::MatrixXd::Zero(k, rv);
  for (int b = 0; b < rv; ++b)
    for (int a = 0; a < ru; ++a) Ju(a + ru * b, a) = v_mean[b], Jv(a + ru * b, b) = u_mean[a];
  const Eigen::MatrixXd M = vl.M.cast<double>();
  CodeMap c;
  c.u_mean = u_mean, c.v_mean = v_mean;
  auto factor = [&](const Eigen::MatrixXd& J, Eigen::MatrixXf& R, Eigen::MatrixXf& R_inv) {
    Eigen::MatrixXd G = norm * (J.transpose() * M * J);
    G.diagonal().array() += 1e-9 * G.diagonal().mean();  // keeps the factor defined
    const Eigen::MatrixXd U = G.llt().matrixU();          // G = U'U
    R = U.cast<float>();
    R_inv = U.inverse().cast<float>();
  };
  factor(Ju, c.R_u, c.R_u_inv);
  factor(Jv, c.R_v, c.R_v_inv);
  return c;
}

void code_map_outputs(const CodeMap& c, const Eigen::VectorXf& u, const Eigen::VectorXf& v, float* yu, float* yv) {
  Eigen::Map<Eigen::VectorXf>(yu, c.R_u.rows()) = c.R_u * (u - c.u_mean);
  Eigen::Map<Eigen::VectorXf>(yv, c.R_v.rows()) = c.R_v * (v - c.v_mean);
}

void code_map_codes(const CodeMap& c, const float* yu, const float* yv, Eigen::VectorXf& u, Eigen::VectorXf& v) {
  u = c.u_mean + c.R_u_inv * Eigen::Map<const Eigen::VectorXf>(yu, c.R_u.rows());
  v = c.v_mean + c.R_v_inv * Eigen::Map<const Eigen::VectorXf>(yv, c.R_v.rows());
}

double vertex_loss_batch(const VertexLoss& vl, const CodeMap& cm, const float* yu, const float* yv,
                         const std::vector<int>& models, float* dyu, float* dyv) {
  const int B = int(models.size()), ru = int(cm.u_mean.size()), rv = int(cm.v_mean.size()), k = ru * rv;
  Eigen::MatrixXf Z(k, B), Uc(ru, B), Vc(rv, B);
  for (int i = 0; i < B; ++i) {
    Eigen::VectorXf u, v;
    code_map_codes(cm, yu + size_t(i) * ru, yv + size_t(i) * rv, u, v);
    Uc.col(i) = u, Vc.col(i) = v;
    for (int b = 0; b < rv; ++b)
      for (int a = 0; a < ru; ++a) Z(a + ru * b, i) = u[a] * v[b];
  }
  const Eigen::MatrixXf MZ = vl.M * Z;
  const double norm = 100.0 / vl.weight_sum;  // cm^2 -> mm^2, mean over the weights
  double L = 0;
  Eigen::VectorXf du(ru), dv(rv);
  for (int i = 0; i < B; ++i) {
    const int m = models[size_t(i)];
    if (m < 0 || m >= int(vl.ready.size()) || !vl.ready[size_t(m)])
      return std::numeric_limits<double>::quiet_NaN();  // not built for this model
    const double li = double(Z.col(i).dot(MZ.col(i))) - 2.0 * double(Z.col(i).dot(vl.B.col(m))) + double(vl.c[m]);
    L += std::max(0.0, li) * norm / B;
    const Eigen::VectorXf g = (MZ.col(i) - vl.B.col(m)) * float(2.0 * norm / B);  // dL/dz
    const Eigen::Map<const Eigen::MatrixXf> G(g.data(), ru, rv);                   // g(a + ru b) = G(a, b)
    du = G * Vc.col(i);
    dv = G.transpose() * Uc.col(i);
    // y = R (code - mean): dL/dy = R^-T dL/dcode.
    Eigen::Map<Eigen::VectorXf>(dyu + size_t(i) * ru, ru) = cm.R_u_inv.transpose() * du;
    Eigen::Map<Eigen::VectorXf>(dyv + size_t(i) * rv, rv) = cm.R_v_inv.transpose() * dv;
  }
  return L;
}

void SketchSet::image(int e, float* out) const {
  const uint64_t* b = bits.data() + size_t(e) * kSketchWords;
  for (int w = 0; w < kSketchWords; ++w)
    for (int j = 0; j < 64; ++j) out[w * 64 + j] = float((b[w] >> j) & 1);
}

void sketch_bits_from_image(const geom::Image& s, uint64_t* bits) {
  std::fill(bits, bits + kSketchWords, 0ull);
  for (size_t p = 0; p < size_t(geom::kSketchSize) * geom::kSketchSize; ++p)
    if (s.pixels[p * size_t(s.channels)] < 128) bits[p / 64] |= 1ull << (p % 64);
}

namespace {

// The shape input of labelled `lines` into dst (code_size floats): the curves'
// samples (NaN where a curve is missing) when code_size is not the code's
// size, else the shape code (the mean code when the fit fails). False: no
// input could be made (a failed fit or bad curves).
bool encode_shape_input(const FaceData& d, const geom::SketchLines& lines, int code_size,
                        const Eigen::VectorXf& mean_code, float* dst) {
  std::string err;
  if (code_size != geom::kShapeCodeSize) {
    Eigen::VectorXf smp, present;
    const bool ok = geom::shape_samples(d.handles, lines, smp, present, err) && smp.size() == code_size;
    for (long k = 0; k < code_size; ++k) dst[k] = ok && present[k] > 0 ? smp[k] : NAN;
    return ok;
  }
  geom::ShapeFitResult fit;
  const bool ok = geom::shape_code_fit(d.shape, lines, fit, err) && fit.code.size() == geom::kShapeCodeSize &&
                  fit.code.allFinite();
  const Eigen::VectorXf& c = ok ? fit.code : mean_code;
  std::copy(c.data(), c.data() + geom::kShapeCodeSize, dst);
  return ok;
}

}  // namespace

bool sketch_set_make(const FaceData& d, const std::vector<int>& models, const SketchSetOptions& o,
                     SketchSet& out, std::string& error, const std::function<void(double)>& progress) {
  if (o.variants < 1) {
    error = "sketch_set_make: variants must be >= 1";
    return false;
  }
  if (!(o.jaw_outline >= 0 && o.jaw_outline <= 1))
    return error = "sketch_set_make: the jaw outline's share must be in 0..1", false;
  if (!(o.extra_lines >= 0 && o.extra_lines <= 1))
    return error = "sketch_set_make: the extra lines' probability must be in 0..1", false;
  if (!(o.rule_ears >= 0 && o.rule_ears <= 1))
    return error = "sketch_set_make: the rule ears' probability must be in 0..1", false;
  if (o.jaw_outline > 0 && d.render.jaw.empty())
    return error = "sketch_set_make: the jaw outline needs the ICT landmarks (loaded with fresh faces)", false;
  out = SketchSet{};
  out.models = models;
  out.variants = o.variants;
  out.bits.assign(size_t(out.count()) * kSketchWords, 0);
  out.code_size = o.shape_samples ? 2 * geom::shape_sample_total(d.handles) : geom::kShapeCodeSize;
  out.codes.assign(size_t(out.count()) * size_t(out.code_size), 0.0f);
  const long n = d.model.bilinear.n(), nv = n / 3;
  Eigen::VectorXf mean_code(geom::kShapeCodeSize);
  mean_code << d.shape.u_mean, d.shape.v_mean;
  std::mutex mu;
  std::string first_error;
  std::atomic<long> failures{0};
  std::atomic<int> done{0};
  const int slots = int(models.size());
  parallel_for_each(slots, o.threads, [&](int s) {
    const int m = models[size_t(s)];
    std::vector<float> g(static_cast<size_t>(n));
    d.coords(m, g.data());
    const Eigen::MatrixXd V = vertices_from_coords(g.data(), nv);
    for (int v = 0; v < o.variants; ++v) {
      const size_t e = size_t(s) * o.variants + v;
      geom::SketchOptions so;
      so.wrinkles = o.wrinkles;
      so.augment = o.augment;
      so.conventions = o.conventions;
      so.convention_params.jaw_outline = o.jaw_outline;
      so.convention_params.extra_lines = o.extra_lines;
      so.convention_params.rule_ears = o.rule_ears;
      so.seed = seed_mix(seed_mix(o.seed, uint64_t(m)), uint64_t(v));
      geom::SketchLines lines;
      std::string err;
      if (!geom::sketch_lines(d.render, V, so, lines, err)) {
        std::lock_guard<std::mutex> l(mu);
        if (first_error.empty()) first_error = "model " + std::to_string(m) + ": " + err;
        continue;
      }
      const bool ok = encode_shape_input(d, lines, out.code_size, mean_code, out.codes.data() + e * size_t(out.code_size));
      geom::sketch_strokes(d.render, so, lines);  // how the lines are drawn: for the picture, after the fit
      geom::Image img = geom::sketch_canvas();
      geom::rasterize_sketch_lines(lines, img);
      sketch_bits_from_image(img, out.bits.data() + e * kSketchWords);
      if (!ok) ++failures;
    }
    const int k = ++done;
    if (progress && (k % 256 == 0 || k == slots)) {
      std::lock_guard<std::mutex> l(mu);
      progress(double(k) / slots);
    }
  });
  if (!first_error.empty()) {
    error = "sketch_set_make: " + first_error;
    return false;
  }
  out.fit_failures = failures;
  return true;
}

bool sketch_set_snap(const FaceData& d, const std::string& model_dir, const std::string& pixel_path, int threads,
                     SketchSet& set, std::string& error) {
  const int T = std::max(1, threads);
  std::vector<FaceInfer> fis(static_cast<size_t>(T));  // a network's buffers are its own: one per thread
  for (FaceInfer& fi : fis)
    if (!face_infer_load(model_dir, pixel_path, "", fi, error)) return false;
  Eigen::VectorXf mean_code(geom::kShapeCodeSize);
  mean_code << d.shape.u_mean, d.shape.v_mean;
  std::atomic<int> next{0};
  std::mutex mu;
  std::string first_error;
  run_threads(T, [&](int me) {
    std::vector<float> x(size_t(geom::kSketchSize) * geom::kSketchSize);
    geom::Image img = geom::sketch_canvas();
    for (int e; (e = next.fetch_add(1)) < set.count();) {
      set.image(e, x.data());
      for (size_t p = 0; p < x.size(); ++p) img.pixels[p * size_t(img.channels)] = x[p] > 0 ? 0 : 255;
      for (int c = 1; c < img.channels; ++c)
        for (size_t p = 0; p < x.size(); ++p) img.pixels[p * size_t(img.channels) + c] = img.pixels[p * size_t(img.channels)];
      geom::SketchLines lines;
      std::string err;
      if (!face_infer_first_labels(fis[size_t(me)], img, x.data(), lines, err)) {
        std::lock_guard<std::mutex> l(mu);
        if (first_error.empty()) first_error = err;
        continue;
      }
      encode_shape_input(d, lines, set.code_size, mean_code, set.codes.data() + size_t(e) * size_t(set.code_size));
    }
  });
  if (!first_error.empty()) return error = "sketch_set_snap: " + first_error, false;
  set.snapped = true;
  return true;
}

}  // namespace s2f::engine
