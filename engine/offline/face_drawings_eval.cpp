#include "engine/offline/face_drawings_eval.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "base/file.h"
#include "base/thread_pool.h"
#include "engine/model_folder.h"
#include "engine/pictures.h"
#include "geom/face/bilinear_model.h"
#include "geom/sketch/ink_distance.h"
#include "geom/sketch/render_sketch.h"

namespace s2f::engine {

namespace fs = std::filesystem;

namespace {

// Stored landmarks are rounded to 0.001 px; anything beyond this is other data.
constexpr double kLandmarkTolerancePx = 0.05;

bool has_png(const fs::path& d) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(d, ec))
    if (e.path().extension() == ".png") return true;
  return false;
}

bool list_styles(const std::string& dir, std::vector<std::string>& styles, std::string& error) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory(ec) && has_png(e.path())) styles.push_back(e.path().filename().string());
  if (ec) {
    error = dir + ": cannot list (" + ec.message() + ")";
    return false;
  }
  std::sort(styles.begin(), styles.end());
  if (styles.empty()) {
    error = dir + ": no style folder with drawings (<style>/<face id>.png)";
    return false;
  }
  return true;
}

// Reads one style's drawing of a face, as infer would take it.
bool read_style_drawing(const std::string& dir, const std::string& style, const std::string& id,
                        std::vector<Image>& drawings, std::string& error) {
  const std::string path = dir + "/" + style + "/" + id + ".png";
  if (!file_exists(path)) {
    error = dir + "/" + style + ": no drawing " + id + ".png (every style draws every face of faces.json)";
    return false;
  }
  Image sketch;
  std::string note;
  if (!read_image(path, 1, sketch, error)) return false;
  if (!sketch_check_plausible(sketch, note, error)) return error = path + ": " + error, false;
  drawings.push_back(std::move(sketch));
  return true;
}

// The bilinear model's floor: its best u, v for a mesh by least squares over
// all coordinates (geom::bilinear_fit_gram, 10 rounds from the mean code)
// through the core's Gram matrix C'C, formed once.
Eigen::MatrixXf bilinear_gram(const geom::BilinearModel& bm, int threads) {
  const long n = bm.n(), k = bm.core.cols(), block = 2048;
  threads = std::max(1, threads);
  std::vector<Eigen::MatrixXd> part(size_t(threads), Eigen::MatrixXd::Zero(k, k));
  run_threads(threads, [&](int t) {
    for (long r0 = block * t; r0 < n; r0 += block * threads) {
      const Eigen::MatrixXd B = bm.core.middleRows(r0, std::min(block, n - r0)).cast<double>();
      part[size_t(t)].selfadjointView<Eigen::Lower>().rankUpdate(B.transpose());
    }
  });
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(k, k);
  for (const Eigen::MatrixXd& p : part) G += p;
  G = G.selfadjointView<Eigen::Lower>();
  return G.cast<float>();
}

Eigen::MatrixXd bilinear_floor(const geom::BilinearModel& bm, const Eigen::MatrixXf& G, const Eigen::MatrixXd& truth) {
  Eigen::VectorXd h = Eigen::VectorXd::Zero(bm.core.cols());  // C't
  for (long v = 0; v < truth.rows(); ++v)
    for (int c = 0; c < 3; ++c) h += truth(v, c) * bm.core.row(3 * v + c).transpose().cast<double>();
  Eigen::VectorXf u = bm.mode_id.colwise().mean().transpose().cast<float>();
  Eigen::VectorXf w = bm.mode_ex.colwise().mean().transpose().cast<float>();
  geom::bilinear_fit_gram(G, h.cast<float>(), 10, u, w);
  const Eigen::VectorXf f = geom::bilinear_eval(bm, u, w);
  return vertices_from_coords(f.data(), truth.rows());
}

}  // namespace

MeshError mesh_error(const FaceMetric& metric, const Eigen::MatrixXd& V, const Eigen::MatrixXd& truth) {
  MeshError e;
  double all = 0, face = 0, front = 0;
  const long n = std::min(V.rows(), truth.rows()), n_front = std::min<long>(n, kIctFrontVertices);
  for (long v = 0; v < n; ++v) {
    const double d = (V.row(v) - truth.row(v)).norm();
    all += d;
    if (size_t(v) < metric.face_region.size() && metric.face_region[size_t(v)]) face += d;
    if (v < n_front) front += d;
  }
  e.mm = n ? metric.mm_per_unit * all / double(n) : 0;
  e.face_mm = metric.region_count ? metric.mm_per_unit * face / double(metric.region_count) : 0;
  e.ict_mm = n_front ? 10.0 * front / double(n_front) : 0;
  double plane = 0, depth = 0;
  for (long v = 0; v < n_front; ++v) {
    const Eigen::RowVector3d d = V.row(v) - truth.row(v);
    plane += d.head<2>().norm(), depth += std::abs(d(2));
  }
  if (n_front) e.ict_plane_mm = 10 * plane / double(n_front), e.ict_depth_mm = 10 * depth / double(n_front);
  return e;
}

bool drawings_evaluate(const DrawingsEvalOptions& o, DrawingsEval& out, std::string& error) {
  DrawingsEval ev;
  ev.dir = o.dir.empty() ? face_set_independent_dir() : o.dir;
  FaceSet set;
  if (!face_set_read(ev.dir + "/faces.json", set, error)) return false;
  ev.styles = o.styles;
  if (ev.styles.empty() && !list_styles(ev.dir, ev.styles, error)) return false;
  // Every drawing is read and checked before the minutes of setup, so that a
  // bad one is refused at once.
  std::vector<std::vector<Image>> sketches(ev.styles.size());
  for (size_t s = 0; s < ev.styles.size(); ++s)
    for (const FaceSetFace& f : set.faces)
      if (!read_style_drawing(ev.dir, ev.styles[s], f.id, sketches[s], error)) return false;

  geom::IctModel ict;
  Eigen::MatrixXd V0;
  Eigen::MatrixXi F;
  std::vector<Eigen::MatrixXd> truth;
  if (!geom::ict_template(o.ict_dir, ict, V0, F, error) || !face_set_meshes(ict, set, o.threads, truth, error))
    return false;
  for (size_t i = 0; i < set.faces.size(); ++i) {
    const Eigen::MatrixX2d L = face_set_project(truth[i], ict.landmarks68);
    const double d = (L - set.faces[i].landmarks).rowwise().norm().maxCoeff();
    ev.landmark_check_px = std::max(ev.landmark_check_px, d);
    if (!(d <= kLandmarkTolerancePx)) {
      error = ev.dir + "/faces.json: " + set.faces[i].id + ": the mesh made from its weights puts the landmarks " +
              std::to_string(d) + " px from the stored ones (other ICT data than the set was made with?)";
      return false;
    }
  }

  FaceInfer fi;
  if (!face_infer_load(o.model_dir.empty() ? model_folder("") : o.model_dir,
                       o.pixel_path.empty() ? weights_folder() + "/pixel_cnn.s2fw" : o.pixel_path,
                       o.full_path.empty() ? weights_folder() + "/pixel_shape_cnn.s2fw" : o.full_path, fi, error))
    return false;
  if (fi.model.bilinear.n() != 3 * truth[0].rows()) {
    error = "drawings_evaluate: the model folder's template and the ICT template differ in size";
    return false;
  }
  ev.metric = face_metric(fi.model.V_template, fi.handles);
  FaceFit fit;
  fit.params = o.fit;
  if (!face_fit_precompute(fi, fit, error)) return false;
  const Eigen::MatrixXd mean_face =
      geom::ict_synthesize(ict, Eigen::VectorXd::Zero(ict.n_identity), Eigen::VectorXd::Zero(ict.n_expression));

  const Eigen::MatrixXf gram = bilinear_gram(fi.model.bilinear, o.threads);
  ev.faces.resize(set.faces.size());
  parallel_for_each(int(set.faces.size()), o.threads, [&](int i) {
    DrawingsFace& df = ev.faces[size_t(i)];
    df.id = set.faces[size_t(i)].id;
    df.strong = set.faces[size_t(i)].sample.sigma > 1.0;
    df.mean_face = mesh_error(ev.metric, mean_face, truth[size_t(i)]);
    df.floor = mesh_error(ev.metric, bilinear_floor(fi.model.bilinear, gram, truth[size_t(i)]), truth[size_t(i)]);
  });
  for (size_t s = 0; s < ev.styles.size(); ++s)
    for (size_t i = 0; i < set.faces.size(); ++i) {
      const std::string path = ev.dir + "/" + ev.styles[s] + "/" + set.faces[i].id + ".png";
      const Image& sketch = sketches[s][i];
      FaceInferResult r;
      FaceInferStages stages;
      Eigen::MatrixXd fitted;
      FaceFitReport fr;
      if (!face_infer_staged(fi, sketch, true, r, stages, nullptr, error) ||
          !face_fit_drawing(fi, fit, sketch, r, fitted, fr, error)) {
        error = path + ": " + error;
        return false;
      }
      ev.faces[i].no_fit.push_back(mesh_error(ev.metric, r.V, truth[i]));
      ev.faces[i].infer.push_back(mesh_error(ev.metric, fitted, truth[i]));
      ev.faces[i].sketch_px.push_back(r.sketch_px);
      double px = 0;
      std::vector<double> by_curve;
      if (!truth_to_ink_px(fi.handles, truth[i], sketch, px, error, &by_curve)) return error = path + ": " + error, false;
      ev.faces[i].truth_px.push_back(px);
      ev.faces[i].truth_px_by_curve.push_back(by_curve);
    }
  out = std::move(ev);
  return true;
}

MeshError drawings_mean(const DrawingsEval& e, int which, int group, int* count, bool no_fit) {
  MeshError m;
  int n = 0;
  for (const DrawingsFace& f : e.faces) {
    if (group >= 0 && int(f.strong) != group) continue;
    const MeshError& x = which == kMeanFace ? f.mean_face
                         : which == kFloor  ? f.floor
                                            : (no_fit ? f.no_fit : f.infer)[size_t(which)];
    m.mm += x.mm, m.face_mm += x.face_mm, m.ict_mm += x.ict_mm, ++n;
    m.ict_plane_mm += x.ict_plane_mm, m.ict_depth_mm += x.ict_depth_mm;
  }
  if (n) m.mm /= n, m.face_mm /= n, m.ict_mm /= n, m.ict_plane_mm /= n, m.ict_depth_mm /= n;
  if (count) *count = n;
  return m;
}

double drawings_mean_truth_px(const DrawingsEval& e, int style) {
  double s = 0;
  for (const DrawingsFace& f : e.faces) s += f.truth_px[size_t(style)];
  return e.faces.empty() ? 0 : s / double(e.faces.size());
}

bool truth_to_ink_px(const geom::CurveHandles& handles, const Eigen::MatrixXd& V, const geom::Image& sketch, double& px,
                     std::string& error, std::vector<double>* per_curve) {
  geom::SketchLines lines;
  if (!geom::sketch_handle_lines(handles, V, lines, error)) return false;
  const Eigen::MatrixXf d = geom::distance_to_ink(sketch);
  // Mean distance over the ink pixels of `drawn`, and their count.
  auto mean_over = [&](const geom::Image& drawn, long& n) {
    double sum = 0;
    n = 0;
    for (int r = 0; r < drawn.height; ++r)
      for (int c = 0; c < drawn.width; ++c)
        if (drawn.pixels[size_t(r) * size_t(drawn.width) + size_t(c)] < 128) sum += double(d(r, c)), ++n;
    return n ? sum / double(n) : 0.0;
  };
  geom::Image drawn = geom::sketch_canvas();
  geom::rasterize_sketch_lines(lines, drawn);
  long n = 0;
  px = mean_over(drawn, n);
  if (!n || !std::isfinite(px)) return error = "truth_to_ink_px: no true lines on the canvas, or no ink", false;
  if (per_curve) {
    per_curve->assign(handles.curves.size(), -1.0);
    for (const geom::SketchCurve& c : lines) {
      geom::Image one = geom::sketch_canvas();
      geom::rasterize_sketch_lines({c}, one);
      long m = 0;
      const double x = mean_over(one, m);
      if (m) (*per_curve)[size_t(c.handle)] = x;
    }
  }
  return true;
}

std::vector<double> drawings_mean_truth_px_by_curve(const DrawingsEval& e, int style) {
  std::vector<double> sum, n;
  for (const DrawingsFace& f : e.faces) {
    const std::vector<double>& x = f.truth_px_by_curve[size_t(style)];
    sum.resize(x.size(), 0.0), n.resize(x.size(), 0.0);
    for (size_t c = 0; c < x.size(); ++c)
      if (x[c] >= 0) sum[c] += x[c], n[c] += 1;
  }
  for (size_t c = 0; c < sum.size(); ++c) sum[c] = n[c] > 0 ? sum[c] / n[c] : -1.0;
  return sum;
}

double drawings_mean_sketch_px(const DrawingsEval& e, int style) {
  double s = 0;
  for (const DrawingsFace& f : e.faces) s += f.sketch_px[size_t(style)];
  return e.faces.empty() ? 0 : s / double(e.faces.size());
}

}  // namespace s2f::engine
