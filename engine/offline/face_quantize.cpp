#include "engine/offline/face_quantize.h"

#include <cmath>

#include <algorithm>
#include <cstdio>

#include "engine/face_regressor.h"
#include "engine/offline/face_data.h"
#include "geom/sketch/shape_code.h"

namespace s2f::engine {

bool face_quantize_to_file(const std::string& in_path, const std::string& out_path, const FaceQuantizeOptions& o,
                           std::vector<nn::QuantizeLayer>& report, std::string& error) {
  nn::WeightsBuilder b;
  return face_quantize(in_path, o, b, report, error) && nn::weights_write(b, out_path, error);
}

bool face_round_fc_to_file(const std::string& in_path, const std::string& out_path, nn::DType type,
                           std::string& error) {
  nn::WeightsFile f;
  nn::WeightsBuilder b;
  return nn::weights_open(in_path, f, error) && nn::net_round_fc(f, type, b, error) &&
         nn::weights_write(b, out_path, error);
}

bool weights_describe(const std::string& path, std::string& text, std::string& error) {
  nn::WeightsFile f;
  if (!nn::weights_open(path, f, error)) return false;
  std::string kind = "?", why;
  nn::weights_get_str(f, "net.kind", kind, why);
  char line[256];
  std::snprintf(line, sizeof line, "%s: version %u, %s, %zu tensors\n", path.c_str(), f.version, kind.c_str(),
                f.tensors.size());
  text = line;
  for (const nn::WeightsTensor& t : f.tensors) {
    std::string dims;
    for (int64_t d : t.dims) dims += (dims.empty() ? "" : "x") + std::to_string(d);
    std::snprintf(line, sizeof line, "  %-22s %-4s %s\n", t.name.c_str(), nn::dtype_name(t.dtype), dims.c_str());
    text += line;
  }
  if (const nn::WeightsKv* kv = nn::weights_find_kv(f, "quant.calibration"); kv && kv->type == nn::KvType::str)
    text += "  quantised, calibration: " + kv->s + "\n";
  return true;
}

std::vector<int> face_calibration_models(const FaceData& d, int n) {
  std::vector<int> models;
  const size_t k = std::min(d.train.size(), size_t(std::max(n, 0)));
  for (size_t i = 0; i < k; ++i) models.push_back(d.train[i * d.train.size() / k]);
  return models;
}

bool face_quantize(const std::string& in_path, const FaceQuantizeOptions& o, nn::WeightsBuilder& out,
                   std::vector<nn::QuantizeLayer>& report, std::string& error) {
  FaceRegressor r;  // checks that it is a face network with its metadata, before the data loads
  if (!face_regressor_load(in_path, 1, r, error)) return false;
  FaceDataOptions dopt;
  dopt.model_dir = o.model_dir;
  dopt.seed = uint64_t(r.data_seed);
  dopt.threads = o.threads;
  dopt.progress = o.progress;
  FaceData d;
  if (!face_data_load(dopt, d, error)) return false;
  return face_quantize_data(d, in_path, o, out, report, error);
}

bool face_quantize_data(const FaceData& d, const std::string& in_path, const FaceQuantizeOptions& o,
                        nn::WeightsBuilder& out, std::vector<nn::QuantizeLayer>& report, std::string& error) {
  if (o.calibration < 1) return error = "face_quantize: the calibration set needs at least one sketch", false;
  nn::WeightsFile f;
  if (!nn::weights_open(in_path, f, error)) return false;
  FaceRegressor r;
  if (!face_regressor_load(in_path, 1, r, error)) return false;
  if (d.seed != uint64_t(r.data_seed))
    return error = "face_quantize: " + in_path + " was trained on another split (data seed)", false;
  int64_t conventions = 0;
  if (const nn::WeightsKv* kv = nn::weights_find_kv(f, "face.conventions"); kv && kv->type == nn::KvType::i64)
    conventions = kv->i;
  const std::vector<int> models = face_calibration_models(d, o.calibration);
  if (models.empty()) return error = "face_quantize: the training split is empty", false;
  SketchSetOptions so;  // as face_train makes its training sketches (variant 0)
  so.wrinkles = r.wrinkles;
  so.shape_samples = r.shape_samples;
  so.augment = true;
  so.conventions = conventions != 0;
  so.seed = uint64_t(r.data_seed);
  so.threads = o.threads;
  SketchSet set;
  if (!sketch_set_make(d, models, so, set, error)) return false;

  std::vector<nn::QuantizeSample> cal(size_t(set.count()));
  for (int e = 0; e < set.count(); ++e) {
    nn::QuantizeSample& s = cal[size_t(e)];
    if (r.image()) {
      s.image.resize(size_t(r.net.config.input_size) * r.net.config.input_size);
      set.image(e, s.image.data());
    }
    if (r.shape()) s.shape.assign(set.code(e), set.code(e) + set.code_size);
  }
  nn::QuantizeOptions qo;
  qo.keep = o.keep;
  qo.clip = o.clip;
  qo.shape_path = o.shape_path;
  qo.calibration = std::to_string(cal.size()) + " training sketches (data seed " + std::to_string(r.data_seed) +
                   ", grid-split training models, variant 0" + (r.wrinkles ? "" : ", no wrinkles") +
                   (conventions ? ", drawing conventions" : "") + ")";
  ThreadPool pool(std::max(1, o.threads));
  return nn::net_quantize(f, cal, qo, o.threads > 1 ? &pool : nullptr, out, report, error);
}

}  // namespace s2f::engine
