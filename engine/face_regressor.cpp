#include "engine/face_regressor.h"

#include "nn/weights.h"

namespace s2f::engine {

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

void sketch_image_input(const geom::Image& s, float* out) {
  for (size_t p = 0; p < size_t(s.width) * s.height; ++p) out[p] = s.pixels[p * size_t(s.channels)] < 128 ? 1.0f : 0.0f;
}

}  // namespace s2f::engine
