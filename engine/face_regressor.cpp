#include "engine/face_regressor.h"

#include <cmath>

#include "nn/weights.h"

namespace s2f::engine {

namespace {

// A string key that may be absent (then `fallback`) and must be `fallback`
// or `other`; `what` names it in the error.
bool read_choice(const nn::WeightsFile& f, const std::string& key, const std::string& fallback,
                 const std::string& other, const std::string& what, std::string& out, std::string& error) {
  out = fallback;
  if (nn::weights_find_kv(f, key) && !nn::weights_get_str(f, key, out, error)) return false;
  if (out != fallback && out != other) return error = "unknown " + what + " '" + out + "'", false;
  return true;
}

}  // namespace

bool face_regressor_load(const std::string& path, int threads, FaceRegressor& r, std::string& error) {
  nn::WeightsFile f;
  if (!nn::weights_open(path, f, error)) return false;
  nn::Net n;
  if (!nn::net_build(f, nn::kernels_best(), {}, n, error)) return false;
  const std::string& k = n.config.kind;
  if (k != "pixel_shape_cnn" && k != "pixel_cnn" && k != "pixel_cnn_single" && k != "shape_nn") {
    error = "face_regressor_load: " + path + ": a " + k + ", not a face network";
    return false;
  }
  std::string variant;
  int64_t wrinkles = 1, seed = 1;
  if (!nn::weights_get_str(f, "face.variant", variant, error) || !nn::weights_get_i64(f, "face.wrinkles", wrinkles, error) ||
      !nn::weights_get_i64(f, "face.data_seed", seed, error)) {
    error = "face_regressor_load: " + path + ": no face metadata (" + error + ")";
    return false;
  }
  std::string input, labels;
  if (!read_choice(f, "face.shape_input", "code", "samples", "shape input", input, error) ||
      !read_choice(f, "face.shape_labels", "exact", "snapped", "shape labels", labels, error))
    return error = "face_regressor_load: " + path + ": " + error, false;
  r.shape_samples = input == "samples";
  r.snapped_labels = labels == "snapped";
  if (r.shape_samples) {  // a curve left out of a drawing is NaN: the network must say what it reads as
    if (n.config.shape_dim <= 0 || n.shape_fill.size() != size_t(n.config.shape_dim))
      return error = "face_regressor_load: " + path + ": reads curve samples but has no shape.fill of " +
                     std::to_string(n.config.shape_dim) + " values", false;
  } else if (n.config.shape_dim > 0 && n.config.shape_dim != geom::kShapeCodeSize) {
    return error = "face_regressor_load: " + path + ": reads " + std::to_string(n.config.shape_dim) +
                   " shape numbers, the shape code has " + std::to_string(geom::kShapeCodeSize), false;
  }
  r.net = std::move(n);
  r.path = path, r.variant = variant, r.wrinkles = wrinkles != 0, r.data_seed = seed;
  r.pool = threads > 1 ? std::make_unique<ThreadPool>(threads) : nullptr;
  return true;
}

bool face_regress(FaceRegressor& r, const float* image, const float* code, Eigen::VectorXf& u, Eigen::VectorXf& v,
                  std::string& error) {
  if (r.net.nodes.empty()) return error = "face_regress: no network loaded", false;
  if ((r.image() && !image) || (r.shape() && !code))
    return error = "face_regress: " + r.variant + " needs " + (r.image() ? "a sketch image" : "a shape code"), false;
  nn::net_forward(r.net, r.image() ? image : nullptr, r.shape() ? code : nullptr, r.pool.get());
  const float* pu = nn::net_output(r.net, "u");
  const float* pv = nn::net_output(r.net, "v");
  if (!pu || !pv) return error = "face_regress: network has no u/v outputs", false;
  int nu = 0, nv = 0;
  for (const auto& b : r.net.config.branches) (b.name == "u" ? nu : nv) = b.out;
  u = Eigen::Map<const Eigen::VectorXf>(pu, nu);
  v = Eigen::Map<const Eigen::VectorXf>(pv, nv);
  if (!u.allFinite() || !v.allFinite()) return error = "face_regress: non-finite output", false;
  return true;
}

bool face_shape_input(const FaceRegressor& r, const geom::ShapeModel& shape, const geom::SketchLines& lines,
                      std::vector<float>& out, double* rms_px, std::string& error) {
  if (r.shape_samples) {
    Eigen::VectorXf s, present;
    if (!geom::shape_samples(shape.handles, lines, s, present, error)) return false;
    out.resize(size_t(s.size()));
    if (s.size() != r.net.config.shape_dim)  // the network was trained on another set of curves
      return error = "face_shape_input: " + r.variant + " reads " + std::to_string(r.net.config.shape_dim) +
                     " curve samples, these curves give " + std::to_string(s.size()), false;
    for (long k = 0; k < s.size(); ++k) out[size_t(k)] = present[k] > 0 ? s[k] : NAN;
    if (rms_px) *rms_px = 0;
    return true;
  }
  geom::ShapeFitResult fit;
  if (!geom::shape_code_fit(shape, lines, fit, error)) return false;
  out.assign(fit.code.data(), fit.code.data() + fit.code.size());
  if (rms_px) *rms_px = fit.rms_pixels;
  return true;
}

void sketch_image_input(const geom::Image& s, float* out) {
  for (size_t p = 0; p < size_t(s.width) * s.height; ++p) out[p] = s.pixels[p * size_t(s.channels)] < 128 ? 1.0f : 0.0f;
}

}  // namespace s2f::engine
