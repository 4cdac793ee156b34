#include "engine/sketch_scan.h"

#include <algorithm>
#include <cmath>

#include "geom/sketch/rasterize_sketch.h"
#include "geom/sketch/render_sketch.h"

namespace s2f::engine {

void sketch_face_box(const FaceInfer& fi, double box[4]) {
  box[0] = box[1] = 1e9, box[2] = box[3] = -1e9;
  for (const geom::CurveHandle& c : fi.handles.curves)
    for (int v : c.vertices) {
      const Eigen::Vector2d p = geom::canvas_from_model(fi.model.V_template(v, 0), fi.model.V_template(v, 1));
      box[0] = std::min(box[0], p.x()), box[1] = std::min(box[1], p.y());
      box[2] = std::max(box[2], p.x()), box[3] = std::max(box[3], p.y());
    }
}

bool sketch_scan_to_canvas(const Image& pic, const double target[4], Image& canvas, SketchScan& scan,
                           std::string& error) {
  if (pic.width <= 0 || pic.height <= 0 || (pic.channels != 1 && pic.channels != 3)) {
    error = "sketch_scan_to_canvas: an empty picture or one with neither 1 nor 3 channels";
    return false;
  }
  const long n = long(pic.width) * pic.height;
  std::vector<uint8_t> grey(static_cast<size_t>(n));
  for (long i = 0; i < n; ++i) {
    int s = 0;
    for (int c = 0; c < pic.channels; ++c) s += pic.pixels[size_t(i * pic.channels + c)];
    grey[size_t(i)] = uint8_t(s / pic.channels);
  }
  // Otsu: the threshold maximising the between-class variance.
  long hist[256] = {};
  for (uint8_t g : grey) ++hist[g];
  double sum = 0;
  for (int t = 0; t < 256; ++t) sum += double(t) * double(hist[t]);
  double best = -1, sum_b = 0;
  long w_b = 0;
  int thr = 128;
  for (int t = 0; t < 256; ++t) {
    w_b += hist[t];
    if (w_b == 0) continue;
    const long w_f = n - w_b;
    if (w_f == 0) break;
    sum_b += double(t) * double(hist[t]);
    const double m_b = sum_b / double(w_b), m_f = (sum - sum_b) / double(w_f);
    const double between = double(w_b) * double(w_f) * (m_b - m_f) * (m_b - m_f);
    if (between > best) best = between, thr = t;
  }
  long dark = 0;
  for (uint8_t g : grey) dark += g <= thr;
  SketchScan f;
  f.threshold = thr;
  f.inverted = dark * 2 > n;
  std::vector<uint8_t> ink(static_cast<size_t>(n));
  f.box[0] = pic.width, f.box[1] = pic.height, f.box[2] = -1, f.box[3] = -1;
  for (int y = 0; y < pic.height; ++y)
    for (int x = 0; x < pic.width; ++x) {
      const uint8_t g = grey[size_t(y) * pic.width + x];
      const bool on = f.inverted ? g > thr : g <= thr;
      ink[size_t(y) * pic.width + x] = on;
      if (!on) continue;
      ++f.ink_pixels;
      f.box[0] = std::min(f.box[0], x), f.box[1] = std::min(f.box[1], y);
      f.box[2] = std::max(f.box[2], x), f.box[3] = std::max(f.box[3], y);
    }
  if (f.ink_pixels < 20 || best <= 0) {
    error = "sketch_scan_to_canvas: no drawing found (" + std::to_string(f.ink_pixels) + " ink pixels)";
    return false;
  }
  const double iw = f.box[2] - f.box[0] + 1, ih = f.box[3] - f.box[1] + 1;
  const double tw = target[2] - target[0], th = target[3] - target[1];
  f.scale = std::min(tw / iw, th / ih);
  for (int k = 0; k < 4; ++k) f.target[k] = target[k];
  const double cx = 0.5 * (f.box[0] + f.box[2]), cy = 0.5 * (f.box[1] + f.box[3]);
  const double tx = 0.5 * (target[0] + target[2]), ty = 0.5 * (target[1] + target[3]);
  // Integral image of the ink: any ink in a footprint is one look-up.
  const int W = pic.width, H = pic.height;
  std::vector<long> I(size_t(W + 1) * (H + 1), 0);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      I[size_t(y + 1) * (W + 1) + x + 1] = ink[size_t(y) * W + x] + I[size_t(y) * (W + 1) + x + 1] +
                                           I[size_t(y + 1) * (W + 1) + x] - I[size_t(y) * (W + 1) + x];
  canvas = geom::sketch_canvas();
  for (int r = 0; r < geom::kSketchSize; ++r)
    for (int c = 0; c < geom::kSketchSize; ++c) {
      // The canvas pixel's square in picture coordinates (pixel centres on integers).
      const double x0 = cx + (c - 0.5 - tx) / f.scale, x1 = cx + (c + 0.5 - tx) / f.scale;
      const double y0 = cy + (r - 0.5 - ty) / f.scale, y1 = cy + (r + 0.5 - ty) / f.scale;
      int a0 = int(std::ceil(x0 - 0.5)), a1 = int(std::floor(x1 - 0.5 + 1e-9));
      int b0 = int(std::ceil(y0 - 0.5)), b1 = int(std::floor(y1 - 0.5 + 1e-9));
      if (a1 < a0) a0 = a1 = int(std::lround(0.5 * (x0 + x1)));  // upscaling: the nearest pixel
      if (b1 < b0) b0 = b1 = int(std::lround(0.5 * (y0 + y1)));
      a0 = std::max(a0, 0), b0 = std::max(b0, 0), a1 = std::min(a1, W - 1), b1 = std::min(b1, H - 1);
      if (a1 < a0 || b1 < b0) continue;
      const long cnt = I[size_t(b1 + 1) * (W + 1) + a1 + 1] - I[size_t(b0) * (W + 1) + a1 + 1] -
                       I[size_t(b1 + 1) * (W + 1) + a0] + I[size_t(b0) * (W + 1) + a0];
      if (cnt > 0) canvas.pixels[size_t(r) * geom::kSketchSize + c] = geom::kInk;
    }
  scan = f;
  return true;
}

std::vector<std::string> sketch_labels_found(const Image& sketch, const geom::SketchLines& snapped) {
  std::vector<std::string> out;
  for (const geom::SketchCurve& c : snapped) {
    if (c.handle < 0 || c.handle >= geom::kCurveCount || c.points.rows() == 0) continue;
    long on = 0;
    for (Eigen::Index i = 0; i < c.points.rows(); ++i) {
      const long x = std::lround(c.points(i, 0)), y = std::lround(c.points(i, 1));
      on += x >= 0 && y >= 0 && x < sketch.width && y < sketch.height &&
            sketch.pixels[size_t(y) * sketch.width + x] < 128;
    }
    if (2 * on >= c.points.rows()) out.push_back(geom::kCurveNames[c.handle]);
  }
  return out;
}

}  // namespace s2f::engine
