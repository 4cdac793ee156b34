#include "engine/face_infer.h"

#include <algorithm>
#include <cstdio>

#include "base/timer.h"
#include "geom/mesh/render_shaded.h"
#include "geom/sketch/ink_components.h"
#include "geom/sketch/ink_distance.h"
#include "geom/sketch/rasterize_sketch.h"
#include "geom/sketch/render_sketch.h"
#include "geom/sketch/snap_to_ink.h"

namespace s2f::engine {

namespace {

constexpr long kMinInkPixels = 50;

// The face of u, v at the handle vertices only (the other rows: the template),
// which is all sketch_handle_lines reads.
Eigen::MatrixXd handle_face(const FaceInfer& fi, const Eigen::VectorXf& u, const Eigen::VectorXf& v) {
  const Eigen::VectorXf x = fi.handle_basis * geom::bilinear_factor_code(fi.model.factor, u, v);
  Eigen::MatrixXd V = fi.model.V_template;
  for (size_t k = 0; k < fi.handle_vertices.size(); ++k)
    for (int c = 0; c < 3; ++c) V(fi.handle_vertices[k], c) = double(x(Eigen::Index(3 * k + c)));
  return V;
}

}  // namespace

bool face_infer_load(const std::string& model_dir, const std::string& pixel_path, const std::string& full_path,
                     FaceInfer& fi, std::string& error) {
  fi.two_pass = !full_path.empty();
  if (!face_model_load(model_dir, fi.model, error) ||
      !geom::read_curve_handles(default_handles_path(), fi.model.F, fi.handles, error))
    return false;
  fi.handle_vertices = geom::curve_handle_vertices(fi.handles);
  const geom::BilinearFactor& factor = fi.model.factor;
  fi.handle_basis.resize(Eigen::Index(3 * fi.handle_vertices.size()), factor.rank());
  for (size_t k = 0; k < fi.handle_vertices.size(); ++k)
    for (int c = 0; c < 3; ++c)
      fi.handle_basis.row(Eigen::Index(3 * k + c)) = factor.basis.row(3 * Eigen::Index(fi.handle_vertices[k]) + c);
  if (fi.two_pass && !geom::read_shape_model(model_dir + "/shape_model.bin", fi.handles, fi.shape, error)) return false;
  if (!face_regressor_load(pixel_path, 1, fi.pixel, error)) return false;
  if (fi.pixel.shape() || !fi.pixel.image()) {
    error = fi.pixel.path + ": the first pass needs a network that reads the image alone (PixelCNN)";
    return false;
  }
  if (!fi.two_pass) return true;
  if (!face_regressor_load(full_path, 1, fi.full, error)) return false;
  if (!fi.full.image() || !fi.full.shape()) {
    error = fi.full.path + ": the second pass needs a network that reads the image and the shape code (PixelShapeCNN)";
    return false;
  }
  return true;
}

bool face_infer_first_labels(FaceInfer& fi, const geom::Image& sketch, const float* x, geom::SketchLines& lines,
                             std::string& error) {
  Eigen::VectorXf u, v;
  if (!face_regress(fi.pixel, x, nullptr, u, v, error) ||
      !geom::sketch_handle_lines(fi.handles, handle_face(fi, u, v), lines, error))
    return false;
  const geom::InkMask ink = geom::ink_mask(sketch);
  for (geom::SketchCurve& c : lines) geom::snap_to_ink(ink, fi.snap_radius_px, c.points);
  return true;
}

namespace {

// Share of ink pixels in 8-connected pieces of at least `min_size` pixels.
double connected_share(const geom::Image& s, int min_size) {
  long ink = 0, kept = 0;
  for (int size : geom::ink_component_sizes(s)) ink += size, kept += size >= min_size ? size : 0;
  return ink ? double(kept) / double(ink) : 0;
}

long ink_count(const geom::Image& s) {
  long ink = 0;
  for (uint8_t p : s.pixels) ink += p < 128;
  return ink;
}

std::string percent(double f) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f%%", 100 * f);
  return b;
}

}  // namespace

bool sketch_check_plausible(geom::Image& sketch, std::string& note, std::string& error) {
  note.clear();
  if (sketch.width != geom::kSketchSize || sketch.height != geom::kSketchSize || sketch.channels != 1) {
    error = "sketch must be " + std::to_string(geom::kSketchSize) + " x " + std::to_string(geom::kSketchSize) + " grey, got " +
            std::to_string(sketch.width) + " x " + std::to_string(sketch.height) + " x " + std::to_string(sketch.channels);
    return false;
  }
  const double total = double(sketch.pixels.size());
  long ink = ink_count(sketch);
  geom::Image s = sketch;
  if (ink > total / 2) {
    if (total - double(ink) < kMinInkPixels) {
      error = "not a sketch: the image is all dark (" + percent(ink / total) + " ink); expected dark lines on white";
      return false;
    }
    for (uint8_t& p : s.pixels) p = uint8_t(255 - p);
    note = "mostly dark (" + percent(ink / total) + "), read as light lines on dark paper: inverted";
    ink = ink_count(s);
  }
  const std::string inv = note.empty() ? "" : " after inverting";
  if (ink < kMinInkPixels) {
    error = "the sketch is (nearly) empty" + inv + ": " + std::to_string(ink) + " ink pixels";
    return false;
  }
  if (ink > 0.35 * total) {
    error = "not a line drawing" + inv + ": " + percent(ink / total) + " of the canvas is ink (at most 35%)";
    return false;
  }
  const double share = connected_share(s, 30);
  if (share < 0.7) {
    error = "not a line drawing" + inv + ": only " + percent(share) +
            " of the ink forms connected lines (pieces of 30+ pixels; at least 70%): noise or specks";
    return false;
  }
  sketch = s;
  return true;
}

bool face_sketch_distance(const geom::CurveHandles& handles, const Eigen::MatrixXd& V, const geom::Image& sketch, double& px,
                          std::string& error) {
  geom::SketchLines lines;
  if (!geom::sketch_handle_lines(handles, V, lines, error)) return false;
  geom::Image drawn = geom::sketch_canvas();
  geom::rasterize_sketch_lines(lines, drawn);
  px = geom::ink_distance(sketch, drawn);
  return true;
}

bool face_infer(FaceInfer& fi, const geom::Image& sketch, FaceInferResult& out, std::string& error) {
  FaceInferStages stages;
  return face_infer_staged(fi, sketch, true, out, stages, nullptr, error);
}

bool face_infer_staged(FaceInfer& fi, const geom::Image& sketch, bool distances, FaceInferResult& out,
                       FaceInferStages& st, geom::SketchLines* snapped, std::string& error) {
  st = FaceInferStages();
  if (sketch.width != geom::kSketchSize || sketch.height != geom::kSketchSize || sketch.channels != 1) {
    error = "sketch must be " + std::to_string(geom::kSketchSize) + " x " + std::to_string(geom::kSketchSize) + " grey, got " +
            std::to_string(sketch.width) + " x " + std::to_string(sketch.height) + " x " + std::to_string(sketch.channels);
    return false;
  }
  Timer t;
  std::vector<float> x(size_t(geom::kSketchSize) * geom::kSketchSize);
  sketch_image_input(sketch, x.data());
  long ink = 0;
  for (float f : x) ink += f > 0;
  st.input = t.ms();
  if (ink < kMinInkPixels) {
    error = "the sketch is (nearly) empty: " + std::to_string(ink) + " ink pixels";
    return false;
  }
  t.reset();
  if (!face_regress(fi.pixel, x.data(), nullptr, out.u, out.v, error)) return false;
  st.networks += t.ms();
  out.shape_fit_rms_px = -1;
  if (snapped) snapped->clear();
  geom::InkMask ink_bits;  // made once, for the rounds' snapping
  for (int round = 0; fi.two_pass && round < std::max(1, fi.snap_rounds); ++round) {
    geom::SketchLines lines;
    std::vector<float> shape_in;
    t.reset();
    const Eigen::MatrixXd Vr = handle_face(fi, out.u, out.v);
    st.bilinear += t.ms();
    t.reset();
    if (!geom::sketch_handle_lines(fi.handles, Vr, lines, error)) return false;
    if (fi.snap_rounds > 0) {
      if (ink_bits.empty()) ink_bits = geom::ink_mask(sketch);
      for (geom::SketchCurve& c : lines) geom::snap_to_ink(ink_bits, fi.snap_radius_px, c.points);
    }
    st.snap += t.ms();
    t.reset();
    if (!face_shape_input(fi.full, fi.shape, lines, shape_in, &out.shape_fit_rms_px, error)) return false;
    st.shape_fit += t.ms();
    t.reset();
    if (!face_regress(fi.full, x.data(), fi.full.shape() ? shape_in.data() : nullptr, out.u, out.v, error))
      return false;
    st.networks += t.ms();
    if (snapped) *snapped = std::move(lines);
  }
  t.reset();
  out.V = face_model_vertices(fi.model, out.u, out.v);
  st.bilinear += t.ms();
  out.sketch_px = out.template_px = -1;
  if (!distances) return true;
  t.reset();
  const bool ok = face_sketch_distance(fi.handles, out.V, sketch, out.sketch_px, error) &&
                  face_sketch_distance(fi.handles, fi.model.V_template, sketch, out.template_px, error);
  st.distance = t.ms();
  return ok;
}

bool face_infer_picture(const FaceInfer& fi, const Image& sketch, const FaceInferResult& r, Image& img,
                        std::string& error) {
  img = Image(1024, 256, 3, 255);
  geom::image_paste(sketch, 0, 0, img);
  Image over(256, 256, 3, 255);
  geom::image_paste(sketch, 0, 0, over);
  for (uint8_t& p : over.pixels) p = p < 128 ? 150 : 255;
  geom::SketchLines lines;
  if (!geom::sketch_handle_lines(fi.handles, r.V, lines, error)) return false;
  const uint8_t red[3] = {220, 30, 30};
  for (const geom::SketchCurve& c : lines) geom::rasterize_polyline(c.points, c.closed, 1.5, over, red);
  geom::image_paste(over, 256, 0, img);
  geom::image_paste(face_picture(r.V, fi.model.F, 256), 512, 0, img);
  return true;
}

}  // namespace s2f::engine
