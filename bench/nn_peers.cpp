// nn peers: the benchmark networks in libtorch and OpenCV dnn, side by side
// with our engine in the same process, on identical weights (one weights file
// image, read by all three) and input. Never linked into the product.
//
//   nn_peers [--runs N] [--json] [--only CASE]
//
// Prints per case: median/p99 latency of each engine, the peer/ours ratios,
// and the normalised MSE of each peer's outputs against ours.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "base/thread_pool.h"
#include "bench/json_figures.h"
#include "nn/bench_cases.h"
#include "nn/net.h"

#ifdef S2F_HAVE_TORCH
#include <torch/torch.h>
#endif
#ifdef S2F_HAVE_OPENCV
#include <opencv2/core/utility.hpp>
#include <opencv2/dnn.hpp>
#endif

using namespace s2f::nn;

namespace {

struct timing {
  double median_ms = 0, p99_ms = 0;
  double cpu_ms = 0;  // median CPU time of the calling thread (1-thread cases: latency without other load)
  std::vector<float> out;  // all branch outputs, concatenated in branch order
  bool ran = false;
};

double thread_cpu_ms() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

timing measure(const std::function<void()>& fn, long runs) {
  for (int i = 0; i < 5; ++i) fn();
  std::vector<double> ms, cpu;
  for (long i = 0; i < runs; ++i) {
    const double c0 = thread_cpu_ms();
    auto t0 = std::chrono::steady_clock::now();
    fn();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    cpu.push_back(thread_cpu_ms() - c0);
  }
  std::sort(ms.begin(), ms.end());
  std::sort(cpu.begin(), cpu.end());
  timing t;
  t.cpu_ms = cpu[cpu.size() / 2];
  t.median_ms = ms[ms.size() / 2];
  t.p99_ms = ms[std::min(ms.size() - 1, size_t(double(ms.size()) * 0.99))];
  t.ran = true;
  return t;
}

double nmse(const std::vector<float>& a, const std::vector<float>& ref) {
  if (a.size() != ref.size() || ref.empty()) return -1;
  double num = 0, den = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    double d = double(a[i]) - ref[i];
    num += d * d;
    den += double(ref[i]) * ref[i];
  }
  return num / den;
}

// fp32 copy of a file tensor (the peers take f32 weights).
std::vector<float> f32_of(const WeightsFile& f, const std::string& name) {
  const WeightsTensor* t = weights_find_tensor(f, name);
  std::vector<float> v(static_cast<size_t>(t->numel()));
  for (size_t i = 0; i < v.size(); ++i) v[i] = weights_tensor_get(*t, int64_t(i));
  return v;
}

#ifdef S2F_HAVE_TORCH
struct torch_net {
  std::map<std::string, torch::Tensor> p;
  NetConfig c;
  torch_net(const WeightsFile& f, const NetConfig& cfg) : c(cfg) {
    for (const ParamSpec& s : net_config_params(c)) {
      std::vector<float> v = f32_of(f, s.name);
      p[s.name] = torch::from_blob(v.data(), s.dims, torch::kFloat32).clone();
    }
  }
  torch::Tensor fc(const std::string& n, const torch::Tensor& x, bool relu) {
    torch::Tensor y = torch::nn::functional::linear(x, p[n + ".weight"], p[n + ".bias"]);
    return relu ? torch::relu(y) : y;
  }
  std::vector<float> forward(const torch::Tensor& image, const torch::Tensor& shape) {
    torch::Tensor x = image;
    for (size_t i = 0; i < c.convs.size(); ++i) {
      const auto& l = c.convs[i];
      const std::string n = "conv" + std::to_string(i + 1);
      x = torch::relu(torch::conv2d(x, p[n + ".weight"], p[n + ".bias"], l.stride, l.pad, 1, l.groups));
      if (l.pool) x = torch::max_pool2d(x, c.pool_size, c.pool_stride);
    }
    x = c.convs.empty() ? shape : x.flatten(1);
    for (size_t i = 0; i < c.fc.size(); ++i) x = fc("fc" + std::to_string(i + 1), x, true);
    std::vector<float> out;
    for (const auto& b : c.branches) {
      torch::Tensor y = x;
      for (size_t i = 0; i < b.fc.size(); ++i) y = fc(b.name + ".fc" + std::to_string(i + 1), y, true);
      if (b.shape_fc) {
        torch::Tensor s = shape;
        for (int d = 0; d < b.shape_depth; ++d) s = fc(s2f::nn::shape_fc_name(b.name, d), s, true);
        y = torch::cat({y, s}, 1);
      }
      y = fc(b.name + ".out", y, false);
      if (b.softmax) y = torch::softmax(y, 1);
      y = y.contiguous();
      out.insert(out.end(), y.data_ptr<float>(), y.data_ptr<float>() + y.numel());
    }
    return out;
  }
};
#endif

#ifdef S2F_HAVE_OPENCV
struct cv_net {
  cv::dnn::Net net;
  std::vector<cv::String> outs;
  bool use_image = true, use_shape = true;
  static cv::Mat blob(const std::vector<float>& v, const std::vector<int64_t>& dims) {
    std::vector<int> d(dims.begin(), dims.end());
    cv::Mat m(int(d.size()), d.data(), CV_32F);
    std::memcpy(m.ptr<float>(), v.data(), v.size() * 4);
    return m;
  }
  cv_net(const WeightsFile& f, const NetConfig& c) {
    // Input layer 0 has one output per name: the image (if any), then the shape code.
    const bool has_image = !c.convs.empty(), has_shape = c.shape_dim > 0 || c.convs.empty();
    std::vector<cv::String> inputs;
    if (has_image) inputs.push_back("image");
    if (has_shape) inputs.push_back("shape");
    net.setInputsNames(inputs);
    const int shape_out = has_image ? 1 : 0;
    use_image = has_image, use_shape = has_shape;
    auto add = [&](const std::string& name, const std::string& type, cv::dnn::LayerParams& lp, int from,
                   int from_out = 0) {
      lp.name = name;
      lp.type = type;
      int id = net.addLayer(name, type, lp);
      net.connect(from, from_out, id, 0);
      return id;
    };
    auto relu = [&](const std::string& n, int from) {
      cv::dnn::LayerParams lp;
      return add(n + ".relu", "ReLU", lp, from);
    };
    auto fc = [&](const std::string& n, int from, int from_out, int out, bool r) {
      cv::dnn::LayerParams lp;
      lp.set("num_output", out);
      lp.set("bias_term", true);
      lp.set("axis", 1);
      const WeightsTensor* w = weights_find_tensor(f, n + ".weight");
      lp.blobs.push_back(blob(f32_of(f, n + ".weight"), w->dims));
      lp.blobs.push_back(blob(f32_of(f, n + ".bias"), {1, int64_t(out)}));
      int id = add(n, "InnerProduct", lp, from, from_out);
      return r ? relu(n, id) : id;
    };
    int x = 0, x_out = 0;
    int ch = 1;
    for (size_t i = 0; i < c.convs.size(); ++i) {
      const auto& l = c.convs[i];
      const std::string n = "conv" + std::to_string(i + 1);
      cv::dnn::LayerParams lp;
      lp.set("kernel_size", l.kernel);
      lp.set("stride", l.stride);
      lp.set("pad", l.pad);
      lp.set("num_output", l.channels);
      lp.set("group", l.groups);
      lp.set("bias_term", true);
      lp.blobs.push_back(blob(f32_of(f, n + ".weight"), {l.channels, ch / l.groups, l.kernel, l.kernel}));
      lp.blobs.push_back(blob(f32_of(f, n + ".bias"), {1, l.channels}));
      x = add(n, "Convolution", lp, x, x_out);
      x_out = 0;
      x = relu(n, x);
      if (l.pool) {
        cv::dnn::LayerParams pp;
        pp.set("pool", "max");
        pp.set("kernel_size", c.pool_size);
        pp.set("stride", c.pool_stride);
        pp.set("ceil_mode", false);  // ours and torch's rounding
        x = add(n + ".pool", "Pooling", pp, x);
      }
      ch = l.channels;
    }
    for (size_t i = 0; i < c.fc.size(); ++i) {
      x = fc("fc" + std::to_string(i + 1), x, x_out, c.fc[i], true);
      x_out = 0;
    }
    for (const auto& b : c.branches) {
      int y = x, y_out = x_out;
      for (size_t i = 0; i < b.fc.size(); ++i) {
        y = fc(b.name + ".fc" + std::to_string(i + 1), y, y_out, b.fc[i], true);
        y_out = 0;
      }
      if (b.shape_fc) {
        int s = fc(b.name + ".shape", 0, shape_out, b.shape_fc, true);
        for (int d = 1; d < b.shape_depth; ++d) s = fc(s2f::nn::shape_fc_name(b.name, d), s, 0, b.shape_fc, true);
        cv::dnn::LayerParams cp;
        cp.set("axis", 1);
        cp.name = b.name + ".concat";
        cp.type = "Concat";
        int id = net.addLayer(cp.name, cp.type, cp);
        net.connect(y, y_out, id, 0);
        net.connect(s, 0, id, 1);
        y = id, y_out = 0;
      }
      y = fc(b.name + ".out", y, y_out, b.out, false);
      std::string last = b.name + ".out";
      if (b.softmax) {
        cv::dnn::LayerParams sp;
        sp.set("axis", 1);
        add(b.name + ".softmax", "Softmax", sp, y);
        last = b.name + ".softmax";
      }
      outs.push_back(last);
    }
    net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  }
  std::vector<float> forward(const cv::Mat& image, const cv::Mat& shape) {
    if (use_image) net.setInput(image, "image");
    if (use_shape) net.setInput(shape, "shape");
    std::vector<cv::Mat> res;
    net.forward(res, outs);
    std::vector<float> out;
    for (auto& m : res) out.insert(out.end(), m.ptr<float>(), m.ptr<float>() + m.total());
    return out;
  }
};
#endif

}  // namespace

int main(int argc, char** argv) {
  long runs = 200;
  bool json = false;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) runs = std::max(10L, std::atol(argv[++i]));
    else if (a == "--json") json = true;
    else if (a == "--only" && i + 1 < argc) only = argv[++i];
    else {
      std::fprintf(stderr, "usage: nn_peers [--runs N] [--json] [--only CASE]\n");
      return 2;
    }
  }
  const Kernels& k = kernels_best();
  auto img = bench_image(256);
  auto shape = bench_shape_code(66);
  using s2f::bench::fixed;
  s2f::bench::Json js = {{"isa", isa_name(k.isa)}, {"runs", runs}};
  double load = -1;
  if (FILE* lf = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(lf, "%lf", &load) != 1) load = -1;
    std::fclose(lf);
  }
  js["load_average"] = fixed(load, 2);
  if (!json) {
    std::printf("nn peers (%s, %ld runs, load average %.2f; latency ms median/p99; ratio = peer / ours; nMSE vs ours)\n",
                isa_name(k.isa), runs, load);
    std::printf("  %-26s %3s  %-15s %-15s %-15s %7s %7s %9s %9s   %s\n", "network", "thr", "ours", "libtorch", "opencv",
                "t/ours", "cv/ours", "nmse_t", "nmse_cv", "1-thread cpu ms: ours/torch/cv");
  }
  js["cases"] = s2f::bench::Json::array();
  bool disagree = false;
  const double kAgreeTol = 1e-6;
  for (const BenchCase& c : bench_cases()) {
    if (!only.empty() && c.name != only) continue;
    WeightsBuilder b;
    net_config_random_weights(c.config, kBenchSeed, c.fc_type, b);
    std::vector<uint8_t> image = weights_serialize(b);
    b = WeightsBuilder();
    WeightsFile f;
    std::string error;
    Net ours;
    if (!weights_parse(image.data(), image.size(), {}, f, error) || !net_build(f, k, {}, ours, error)) {
      std::fprintf(stderr, "nn_peers: %s\n", error.c_str());
      return 1;
    }
    std::unique_ptr<s2f::ThreadPool> pool;
    if (c.threads > 1) pool = std::make_unique<s2f::ThreadPool>(c.threads);
    timing t_ours = measure([&] { net_forward(ours, img.data(), shape.data(), pool.get()); }, runs);
    t_ours.out = net_outputs(ours);
    pool.reset();
    timing t_torch, t_cv;
#ifdef S2F_HAVE_TORCH
    {
      torch::InferenceMode guard;
      torch::set_num_threads(c.threads);
      torch_net tn(f, c.config);
      torch::Tensor ti = torch::from_blob(img.data(), {1, 1, 256, 256}, torch::kFloat32).clone();
      torch::Tensor ts = torch::from_blob(shape.data(), {1, 66}, torch::kFloat32).clone();
      std::vector<float> o;
      t_torch = measure([&] { o = tn.forward(ti, ts); }, runs);
      t_torch.out = o;
    }
#endif
#ifdef S2F_HAVE_OPENCV
    {
      cv::setNumThreads(c.threads);
      cv_net cn(f, c.config);
      int dims[4] = {1, 1, 256, 256};
      cv::Mat ci(4, dims, CV_32F, img.data());
      int sd[2] = {1, 66};
      cv::Mat cs(2, sd, CV_32F, shape.data());
      std::vector<float> o;
      t_cv = measure([&] { o = cn.forward(ci, cs); }, runs);
      t_cv.out = o;
    }
#endif
    const double e_t = t_torch.ran ? nmse(t_torch.out, t_ours.out) : -1;
    const double e_cv = t_cv.ran ? nmse(t_cv.out, t_ours.out) : -1;
    auto cell = [](const timing& t) {
      char buf[64];
      if (!t.ran) return std::string("n/a");
      std::snprintf(buf, sizeof buf, "%.3f/%.3f", t.median_ms, t.p99_ms);
      return std::string(buf);
    };
    auto ratio = [&](const timing& t) { return t.ran ? t.median_ms / t_ours.median_ms : 0.0; };
    if (!json)
      std::printf("  %-26s %3d  %-15s %-15s %-15s %7.2f %7.2f %9.2g %9.2g   %s\n",
                  (c.name + (c.fc_type == DType::f32 ? "" : "*")).c_str(), c.threads, cell(t_ours).c_str(),
                  cell(t_torch).c_str(), cell(t_cv).c_str(), ratio(t_torch), ratio(t_cv), e_t, e_cv,
                  c.threads == 1 ? (std::to_string(t_ours.cpu_ms).substr(0, 6) + "/" + std::to_string(t_torch.cpu_ms).substr(0, 6) +
                                    "/" + std::to_string(t_cv.cpu_ms).substr(0, 6)).c_str()
                                 : "-");
    js["cases"].push_back({{"name", c.name}, {"threads", c.threads}, {"fc_dtype", dtype_name(c.fc_type)},
                           {"ours_ms", fixed(t_ours.median_ms, 3)}, {"ours_p99_ms", fixed(t_ours.p99_ms, 3)},
                           {"torch_ms", fixed(t_torch.median_ms, 3)}, {"torch_p99_ms", fixed(t_torch.p99_ms, 3)},
                           {"opencv_ms", fixed(t_cv.median_ms, 3)}, {"opencv_p99_ms", fixed(t_cv.p99_ms, 3)},
                           {"torch_ratio", fixed(ratio(t_torch), 3)}, {"opencv_ratio", fixed(ratio(t_cv), 3)},
                           {"torch_nmse", s2f::bench::sig(e_t, 3)}, {"opencv_nmse", s2f::bench::sig(e_cv, 3)},
                           {"ours_cpu_ms", fixed(t_ours.cpu_ms, 3)}, {"torch_cpu_ms", fixed(t_torch.cpu_ms, 3)},
                           {"opencv_cpu_ms", fixed(t_cv.cpu_ms, 3)}});
    // Same weights, same input: any real disagreement is a bug in someone's graph.
    if (e_t > kAgreeTol || e_cv > kAgreeTol) disagree = true;
  }
  if (json) std::printf("%s\n", s2f::bench::json_line(js).c_str());
  else std::printf("  (* ours with bf16 FC weights; the peers run the same weights widened to f32)\n");
  if (disagree) {
    std::fprintf(stderr, "nn_peers: outputs disagree (nMSE above %g)\n", kAgreeTol);
    return 3;
  }
  return 0;
}
