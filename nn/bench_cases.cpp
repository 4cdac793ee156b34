#include "nn/bench_cases.h"

#include <cmath>
#include <random>

namespace s2f::nn {

std::vector<BenchCase> bench_cases() {
  // AlexNet's widths without its two-GPU grouping: 1.7x the conv work.
  NetConfig dense = net_config_pixel_shape_cnn(true);
  for (auto& l : dense.convs) l.groups = 1;
  return {
      {"pixel_shape_cnn_full", net_config_pixel_shape_cnn(true), 1, DType::f32},
      {"pixel_shape_cnn_full", net_config_pixel_shape_cnn(true), 2, DType::f32},
      {"pixel_shape_cnn_full_bf16", net_config_pixel_shape_cnn(true), 2, DType::bf16},
      {"pixel_shape_cnn_full_dense", dense, 2, DType::f32},
      {"pixel_shape_cnn_shipped", net_config_pixel_shape_cnn(false), 1, DType::f32},
      {"pixel_shape_cnn_shipped_bf16", net_config_pixel_shape_cnn(false), 1, DType::bf16},
      {"gesture_cnn", net_config_gesture_cnn(), 1, DType::f32},
  };
}

std::vector<float> bench_image(int size) {
  // An ellipse "face outline" plus a few random strokes, one pixel wide.
  std::vector<float> img(size_t(size) * size, 0.0f);
  auto dot = [&](double x, double y) {
    int ix = int(x), iy = int(y);
    if (ix >= 0 && iy >= 0 && ix < size && iy < size) img[size_t(iy) * size + ix] = 1.0f;
  };
  for (int t = 0; t < 2000; ++t) {
    double a = 2 * M_PI * t / 2000;
    dot(size / 2 + 0.35 * size * std::cos(a), size / 2 + 0.45 * size * std::sin(a));
  }
  std::mt19937_64 rng(7);
  for (int s = 0; s < 12; ++s) {
    double x = double(rng() % size), y = double(rng() % size);
    double dx = (double(rng() % 200) - 100) / 100, dy = (double(rng() % 200) - 100) / 100;
    for (int t = 0; t < size / 4; ++t) dot(x + dx * t, y + dy * t);
  }
  return img;
}

std::vector<float> bench_shape_code(int dim) {
  std::vector<float> v(static_cast<size_t>(dim));
  for (int i = 0; i < dim; ++i) v[size_t(i)] = float(std::sin(0.7 * i + 0.3));
  return v;
}

}  // namespace s2f::nn
