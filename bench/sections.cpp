#include "bench/sections.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "bench/deform_cases.h"
#include "engine/face_fit.h"
#include "engine/face_infer.h"
#include "engine/gesture_classifier.h"
#include "engine/gesture_reading.h"
#include "engine/model_folder.h"
#include "engine/session_file.h"
#include "engine/session_live.h"
#include "geom/face/gram_matrix.h"
#include "geom/sketch/render_sketch.h"
#include "nn/bench_cases.h"
#include "nn/net.h"
#include "nn/peak.h"
#include "nn/quantize.h"
#include "base/file.h"
#include "base/source_dirs.h"
#include "base/timer.h"

namespace s2f::bench {

namespace {

struct Latency {
  double median_ms, p99_ms, min_ms;
  double cpu_median_ms;  // calling thread's CPU time: the Latency without other processes
};                       // (meaningful for 1-thread cases only)

double thread_cpu_ms() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

Latency measure(const std::function<void()>& fn, long runs) {
  for (int i = 0; i < 5; ++i) fn();  // warm caches, pages and the pool's threads
  std::vector<double> ms, cpu;
  ms.reserve(size_t(runs));
  cpu.reserve(size_t(runs));
  for (long i = 0; i < runs; ++i) {
    const double c0 = thread_cpu_ms();
    auto t0 = std::chrono::steady_clock::now();
    fn();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    cpu.push_back(thread_cpu_ms() - c0);
  }
  std::sort(ms.begin(), ms.end());
  std::sort(cpu.begin(), cpu.end());
  const size_t n = ms.size();
  return {ms[n / 2], ms[std::min(n - 1, size_t(double(n) * 0.99))], ms[0], cpu[n / 2]};
}

// 1-minute load average before the section ran: on the shared 2-core machine
// a figure taken at load >= 1 is not a clean one.
double load_average() {
  double l = -1;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &l) != 1) l = -1;
    std::fclose(f);
  }
  return l;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// A and B alternating run by run, so a change of machine load hits both alike.
std::pair<Latency, Latency> measure_ab(const std::function<void()>& a, const std::function<void()>& b, long runs) {
  std::vector<double> ta, tb;
  auto one = [](const std::function<void()>& fn) {
    auto t0 = std::chrono::steady_clock::now();
    fn();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  for (int i = 0; i < 5; ++i) a(), b();
  for (long i = 0; i < runs; ++i) ta.push_back(one(a)), tb.push_back(one(b));
  auto lat = [](std::vector<double>& v) {
    std::sort(v.begin(), v.end());
    return Latency{v[v.size() / 2], v[std::min(v.size() - 1, size_t(double(v.size()) * 0.99))], v[0], 0};
  };
  return {lat(ta), lat(tb)};
}

// |got - ref|^2 / |ref|^2 (the plain squared error when ref is zero).
double nmse(const std::vector<float>& got, const std::vector<float>& ref) {
  double num = 0, den = 0;
  for (size_t i = 0; i < ref.size(); ++i)
    num += double(got[i] - ref[i]) * (got[i] - ref[i]), den += double(ref[i]) * ref[i];
  return den > 0 ? num / den : num;
}

// int8 against f32, the same network (random seeded weights, quantised by
// nn::net_quantize on the bench input: speed only, the accuracy is `eval`'s),
// alternating runs. Sets the section's "int8" object and appends text lines.
bool bench_nn_int8(const nn::Kernels& k, long runs, Json& js, std::ostringstream& tx, std::string& error) {
  using namespace s2f::nn;
  auto img = bench_image(256);
  auto shape = bench_shape_code(66);
  tx << "  int8 weights vs f32 (" << k.i8_variant << "; same network, runs alternating):\n"
     << "  network                     threads   f32 ms   int8 ms  speedup  output nMSE\n";
  js = {{"variant", k.i8_variant}, {"cases", Json::array()}};
  for (const BenchCase& c : bench_cases()) {
    if (c.fc_type != DType::f32 || c.name == "pixel_shape_cnn_full_dense") continue;
    WeightsBuilder b;
    net_config_random_weights(c.config, kBenchSeed, DType::f32, b);
    const std::vector<uint8_t> fimg = weights_serialize(b);
    WeightsFile ff, qf;
    Net nf, nq;
    if (!weights_parse(fimg.data(), fimg.size(), {}, ff, error) || !net_build(ff, k, {}, nf, error)) return false;
    QuantizeSample cal{img, std::vector<float>(shape.begin(), shape.begin() + c.config.shape_dim)};
    std::vector<QuantizeLayer> report;
    WeightsBuilder qb;
    if (!net_quantize(ff, {cal}, {}, nullptr, qb, report, error)) return false;
    const std::vector<uint8_t> qimg = weights_serialize(qb);
    if (!weights_parse(qimg.data(), qimg.size(), {}, qf, error) || !net_build(qf, k, {}, nq, error)) return false;
    std::unique_ptr<ThreadPool> pool;
    if (c.threads > 1) pool = std::make_unique<ThreadPool>(c.threads);
    auto [lf, lq] = measure_ab([&] { net_forward(nf, img.data(), shape.data(), pool.get()); },
                               [&] { net_forward(nq, img.data(), shape.data(), pool.get()); }, runs);
    const double err = nmse(net_outputs(nq), net_outputs(nf));
    js["cases"].push_back({{"name", c.name}, {"threads", c.threads}, {"f32_median_ms", fixed(lf.median_ms, 3)},
                           {"int8_median_ms", fixed(lq.median_ms, 3)}, {"speedup", fixed(lf.median_ms / lq.median_ms, 2)},
                           {"output_nmse_vs_f32", sig(err, 3)}});
    char line[200];
    std::snprintf(line, sizeof line, "  %-27s %7d %8.3f %9.3f %7.2fx %12.3g\n", c.name.c_str(), c.threads, lf.median_ms,
                  lq.median_ms, lf.median_ms / lq.median_ms, err);
    tx << line;
  }
  return true;
}

// The conv trunk of a net: its conv FLOPs and which nodes (convs and pools) it is.
double trunk_flops(const nn::Net& n) {
  double f = 0;
  for (const nn::Node& nd : n.nodes)
    if (nd.op == nn::NodeOp::conv) {
      const nn::ConvDesc& d = nd.conv;
      f += 2.0 * d.oc * d.oh * d.ow * (d.ic / nd.conv_groups_file) * d.kh * d.kw;
    }
  return f;
}

struct NetTimes {
  Latency total;
  double trunk_median_ms;  // convs + pools, from the per-node clock
};

// Forward passes of the nets in turn (a, b, a, b, ...) so a load change on the
// shared machine hits every one alike: the A/B of the kernels.
std::vector<NetTimes> measure_nets(const std::vector<nn::Net*>& nets, const float* img, const float* shape,
                                   ThreadPool* pool, long runs) {
  std::vector<std::vector<double>> ms(nets.size()), cpu(nets.size()), trunk(nets.size());
  std::vector<double> node_ms;
  for (int i = 0; i < 5; ++i)  // warm caches, pages and the pool's threads
    for (nn::Net* n : nets) nn::net_forward(*n, img, shape, pool);
  for (long r = 0; r < runs; ++r)
    for (size_t i = 0; i < nets.size(); ++i) {
      const double c0 = thread_cpu_ms();
      const auto t0 = std::chrono::steady_clock::now();
      nn::net_forward(*nets[i], img, shape, pool, &node_ms);
      ms[i].push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      cpu[i].push_back(thread_cpu_ms() - c0);
      double t = 0;
      for (size_t k = 0; k < node_ms.size(); ++k)
        if (nets[i]->nodes[k].op == nn::NodeOp::conv || nets[i]->nodes[k].op == nn::NodeOp::maxpool) t += node_ms[k];
      trunk[i].push_back(t);
    }
  std::vector<NetTimes> out;
  for (size_t i = 0; i < nets.size(); ++i) {
    std::sort(ms[i].begin(), ms[i].end());
    std::sort(cpu[i].begin(), cpu[i].end());
    std::sort(trunk[i].begin(), trunk[i].end());
    const size_t n = ms[i].size();
    out.push_back({{ms[i][n / 2], ms[i][std::min(n - 1, size_t(double(n) * 0.99))], ms[i][0], cpu[i][n / 2]},
                   trunk[i][n / 2]});
  }
  return out;
}

// nn: batch-1 Latency of the benchmark networks on random seeded weights, each
// with the Winograd 3x3 convs (the default) and with the direct kernel for
// every conv (the previous path), alternating run by run.
bool bench_nn(const BenchOptions& opt, SectionResult& out, std::string& error) {
  using namespace s2f::nn;
  const Kernels* k = &kernels_best();
  if (!opt.isa.empty()) {
    Isa want = opt.isa == "scalar" ? Isa::scalar
               : opt.isa == "avx2"   ? Isa::avx2
               : opt.isa == "neon"   ? Isa::neon
                                     : Isa::avx512;
    if (opt.isa != "scalar" && opt.isa != "avx2" && opt.isa != "avx512" && opt.isa != "neon") {
      error = "--isa must be scalar, avx2, avx512 or neon";
      return false;
    }
    k = kernels_for(want);
    if (!k) {
      error = "this CPU cannot run --isa " + opt.isa;
      return false;
    }
  }
  const Isa peak_isa = k->isa == Isa::scalar ? kernels_best().isa : k->isa;
  const double load = load_average();
  const double peak1 = fma_peak_gflops(peak_isa, 1), peak2 = fma_peak_gflops(peak_isa, 2);
  std::ostringstream tx;
  Json cases = Json::array();
  tx << "nn (" << isa_name(k->isa) << ", " << opt.runs << " runs, FMA peak " << fmt("%.1f", peak1)
     << " GFLOP/s on 1 thread, " << fmt("%.1f", peak2) << " on 2; load average " << fmt("%.2f", load) << ")\n";
  tx << "  conv: wino = Winograd F(2x2,3x3) and F(2x2,5x5) for the stride-1 3x3 and 5x5 convs, direct = the"
        " direct kernel for all (previous); trunk = convs + pools\n";
  tx << "  network                     threads  fc    conv    median ms   p99 ms   GFLOP/s  % peak   cpu ms"
        "  trunk ms  trunk % peak\n";
  auto img = bench_image(256);
  auto shape = bench_shape_code(66);
  std::vector<float> ref_out;  // f32 full-width outputs, to measure the bf16 loss
  std::unique_ptr<Net> nets[2];  // Winograd, direct
  std::string built;
  for (const BenchCase& c : bench_cases()) {
    const std::string key = c.name + dtype_name(c.fc_type);
    if (key != built) {
      WeightsBuilder b;
      net_config_random_weights(c.config, kBenchSeed, c.fc_type, b);
      std::vector<uint8_t> image = weights_serialize(b);
      b = WeightsBuilder();
      WeightsFile f;
      if (!weights_parse(image.data(), image.size(), {}, f, error)) return false;
      for (int v = 0; v < 2; ++v) {
        nets[v].reset();
        nets[v] = std::make_unique<Net>();
        NetBuildOptions o;
        o.winograd = v == 0;
        if (!net_build(f, *k, o, *nets[v], error)) return false;
      }
      built = key;
    }
    std::unique_ptr<ThreadPool> pool;
    if (c.threads > 1) pool = std::make_unique<ThreadPool>(c.threads);
    const std::vector<NetTimes> times =
        measure_nets({nets[0].get(), nets[1].get()}, img.data(), shape.data(), pool.get(), opt.runs);
    for (int v = 0; v < 2; ++v) {
      Net& n = *nets[v];
      nn::net_forward(n, img.data(), shape.data(), pool.get());
      const std::vector<float> outv = net_outputs(n);
      double err = -1;
      if (v == 0 && c.name == "pixel_shape_cnn_full" && c.fc_type == DType::f32) ref_out = outv;
      if (v == 0 && c.name == "pixel_shape_cnn_full_bf16" && ref_out.size() == outv.size()) {
        err = nmse(outv, ref_out);
      }
      const Latency& l = times[size_t(v)].total;
      const double trunk_ms = times[size_t(v)].trunk_median_ms;
      const double gflops = n.flops / (l.median_ms * 1e6), trunk_gflops = trunk_flops(n) / (trunk_ms * 1e6);
      const double peak = c.threads > 1 ? peak2 : peak1;
      const char* conv = v == 0 ? "wino" : "direct";
      Json jc = {{"name", c.name}, {"threads", c.threads}, {"fc_dtype", dtype_name(c.fc_type)}, {"conv", conv},
                 {"gflop", fixed(n.flops * 1e-9, 4)}, {"median_ms", fixed(l.median_ms, 3)},
                 {"p99_ms", fixed(l.p99_ms, 3)}, {"min_ms", fixed(l.min_ms, 3)},
                 {"cpu_median_ms", fixed(l.cpu_median_ms, 3)}, {"gflops", fixed(gflops, 2)},
                 {"peak_share", fixed(peak > 0 ? gflops / peak : 0, 3)}, {"trunk_gflop", fixed(trunk_flops(n) * 1e-9, 4)},
                 {"trunk_median_ms", fixed(trunk_ms, 3)}, {"trunk_gflops", fixed(trunk_gflops, 2)},
                 {"trunk_peak_share", fixed(peak > 0 ? trunk_gflops / peak : 0, 3)}};
      if (err >= 0) jc["output_nmse_vs_f32"] = sig(err, 3);
      cases.push_back(jc);
      char line[240];
      std::snprintf(line, sizeof line, "  %-27s %7d  %-5s %-6s %10.3f %8.3f %9.1f %6.1f%% %8s %9.3f %12.1f%%\n",
                    c.name.c_str(), c.threads, dtype_name(c.fc_type), conv, l.median_ms, l.p99_ms, gflops,
                    peak > 0 ? 100 * gflops / peak : 0.0, c.threads == 1 ? fmt("%.3f", l.cpu_median_ms).c_str() : "-",
                    trunk_ms, peak > 0 ? 100 * trunk_gflops / peak : 0.0);
      tx << line;
      if (err >= 0) tx << "    bf16 FC weights: output nMSE vs f32 " << fmt("%.3g", err) << "\n";
    }
    tx << "    wino vs direct: x" << fmt("%.2f", times[1].total.median_ms / times[0].total.median_ms)
       << " network, x" << fmt("%.2f", times[1].trunk_median_ms / times[0].trunk_median_ms) << " trunk\n";
  }
  Json int8;
  if (!bench_nn_int8(*k, opt.runs, int8, tx, error)) return false;
  out.json = {{"isa", isa_name(k->isa)}, {"runs", opt.runs}, {"load_average", fixed(load, 2)},
              {"fma_peak_gflops", {{"1", fixed(peak1, 1)}, {"2", fixed(peak2, 1)}}}, {"cases", cases},
              {"int8", int8}};
  out.text = tx.str();
  return true;
}

// deform: prefactored Laplacian handle deformation on the ICT template
// (bench/deform_cases.h; CHOLMOD and CGAL peers run in bench/deform_peers).
bool bench_deform_section(const BenchOptions& opt, SectionResult& out, std::string& error) {
  DeformBenchResult r;
  if (!bench_deform("", int(std::min(opt.runs, 50L)), r, error)) return false;
  out.json = bench_deform_json(r);
  out.text = bench_deform_text(r);
  return true;
}

// gesture: one stroke's classification on one thread as the engine runs it
// (engine::gesture_classify_stroke: picture, CNN, geometric reading) and the
// reading alone, on the shipped weights; target under 2 ms.
bool bench_gesture(const BenchOptions& opt, SectionResult& out, std::string& error) {
  engine::GestureClassifier c;
  if (!engine::gesture_classifier_load(s2f::source_dir() + "/weights/gesture_cnn.s2fw", c, error))
    return false;
  const double pi = 3.14159265358979323846;
  struct Case {
    const char* name;
    Eigen::MatrixX2d stroke;
  };
  std::vector<Case> cases;
  auto curve = [&](int n, const std::function<Eigen::Vector2d(double)>& f) {
    Eigen::MatrixX2d m(n, 2);
    for (int i = 0; i < n; ++i) m.row(i) = f(double(i) / (n - 1)).transpose();
    return m;
  };
  cases.push_back({"line", curve(40, [](double t) { return Eigen::Vector2d(60 + 100 * t, 90 + 30 * t); })});
  cases.push_back({"region", curve(120, [&](double t) {
                     return Eigen::Vector2d(128 + 50 * std::cos(2.1 * pi * t), 100 + 35 * std::sin(2.1 * pi * t));
                   })});
  cases.push_back({"left_arrow", curve(60, [](double t) {
                     return Eigen::Vector2d(100 + 60 * std::abs(2 * t - 1), 150 + 80 * (t - 0.5));
                   })});
  cases.push_back({"up_roll_3", curve(300, [&](double t) {
                     const double u = -pi + t * 6 * pi;
                     return Eigen::Vector2d(90 + 6 * (u - 2.2 * std::sin(u)), 120 - 6 * (2.2 * std::cos(u) - 1));
                   })});
  const double load = load_average();
  std::ostringstream tx;
  Json js = {{"runs", opt.runs}, {"load_average", fixed(load, 2)}, {"target_ms", 2}, {"cases", Json::array()}};
  tx << "gesture (" << opt.runs << " runs, 1 thread, " << c.path << "; load average " << fmt("%.2f", load)
     << "; target < 2 ms)\n";
  tx << "  stroke        class         classify median ms   p99 ms   cpu ms   reading median ms\n";
  for (const Case& k : cases) {
    engine::GestureResult r;
    std::string err;
    const Latency l = measure([&] { engine::gesture_classify_stroke(c, k.stroke, r, err); }, opt.runs);
    if (!err.empty()) return error = err, false;
    volatile int sink = 0;
    const Latency lr = measure([&] { sink = sink + engine::gesture_read(k.stroke).loops; }, opt.runs);
    const char* cls = r.cls >= 0 ? engine::gesture_name(engine::Gesture(r.cls)) : "none";
    js["cases"].push_back({{"stroke", k.name}, {"class", cls}, {"median_ms", fixed(l.median_ms, 3)},
                           {"p99_ms", fixed(l.p99_ms, 3)}, {"cpu_median_ms", fixed(l.cpu_median_ms, 3)},
                           {"reading_median_ms", fixed(lr.median_ms, 4)}});
    char line[200];
    std::snprintf(line, sizeof line, "  %-13s %-13s %18.3f %8.3f %8.3f %19.4f\n", k.name, cls, l.median_ms, l.p99_ms,
                  l.cpu_median_ms, lr.median_ms);
    tx << line;
  }
  out.json = js;
  out.text = tx.str();
  return true;
}

// engine: stroke to updated mesh in a sketching session, replaying the
// recorded sessions' strokes (tests/data/sessions/) op by op, split by stage,
// per mode; and the live worker's face rate while a stroke is drawn at 120 Hz.
struct StageSamples {
  std::vector<double> total, rasterise, label_snap, shape_fit, networks, bilinear, fit, deform, normals;
  void add(const engine::SessionTimings& t) {
    total.push_back(t.total), rasterise.push_back(t.rasterise), label_snap.push_back(t.label_snap);
    shape_fit.push_back(t.shape_fit), networks.push_back(t.networks), bilinear.push_back(t.bilinear);
    fit.push_back(t.fit), deform.push_back(t.deform), normals.push_back(t.normals);
  }
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(double(v.size()) * q))];
}

bool bench_engine(const BenchOptions& opt, SectionResult& out, std::string& error) {
  const double load = load_average();
  engine::SessionEngine e;
  if (!engine::session_engine_load(engine::model_folder(""), s2f::source_dir() + "/weights", e, error))
    return false;
  const std::string dir = s2f::source_dir() + "/tests/data/sessions/";
  std::map<std::string, StageSamples> by_mode;
  const long rounds = std::max(2L, std::min(opt.runs / 20, 10L));
  engine::Stroke live_stroke;
  engine::Session live_base;
  for (const char* name : {"initial.json", "follow_up.json", "refine.json"}) {
    std::vector<engine::SessionOp> ops;
    uint64_t hash = 0;
    if (!engine::session_file_read(dir + name, ops, hash, error)) return false;
    for (long r = 0; r < rounds; ++r) {
      engine::Session s;
      engine::session_start(e, s);
      for (const engine::SessionOp& op : ops) {
        const engine::SessionMode mode = s.state.mode;
        const bool timed = op.kind == engine::SessionOpKind::stroke || op.kind == engine::SessionOpKind::gesture ||
                           op.kind == engine::SessionOpKind::bulge;
        if (timed && mode == engine::SessionMode::initial && live_stroke.points.rows() == 0 &&
            std::string(name) == "initial.json" && s.state.strokes.size() == 7) {
          live_stroke = op.stroke, live_base = s;  // the mouth, drawn on a face of 7 strokes
        }
        if (!engine::session_apply(s, op, error)) return false;
        if (timed && r > 0) by_mode[engine::session_mode_name(mode)].add(s.timings);  // round 0 warms up
      }
      if (engine::session_mesh_hash(s.state.V) != hash) {
        error = std::string(name) + ": the replay does not match its checksum";
        return false;
      }
    }
  }
  // Live updates: the stroke so far posted at each of its points, 120 per second.
  engine::LiveUpdater live;
  engine::live_start(live);
  const auto t0 = std::chrono::steady_clock::now();
  for (Eigen::Index n = 2; n <= live_stroke.points.rows(); ++n) {
    engine::Stroke part;
    part.points = live_stroke.points.topRows(n);
    engine::live_post(live, live_base, part);
    std::this_thread::sleep_until(t0 + std::chrono::microseconds(long(1e6 * double(n) / 120.0)));
  }
  const double drawing_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  engine::live_drain(live);
  engine::live_stop(live);
  const double rate = double(live.computed) / drawing_s;

  // Autosave: the app rewrites the whole session file after every operation;
  // timed at the stroke cap (the recorded strokes repeated to
  // kSessionMaxStrokes draws), best of three. The session keeps each logged
  // op's text (Session::log_text), so a write serialises the new op only,
  // then joins the texts and writes the bytes; beside it, the whole log
  // serialised afresh, as every write did before.
  std::vector<engine::SessionOp> recorded, log;
  uint64_t unused = 0;
  if (!engine::session_file_read(dir + "initial.json", recorded, unused, error)) return false;
  for (size_t k = 0; log.size() < engine::kSessionMaxStrokes; ++k)
    if (recorded[k % recorded.size()].kind == engine::SessionOpKind::stroke) log.push_back(recorded[k % recorded.size()]);
  const std::string autosave = s2f::binary_dir() + "/bench_autosave.json";
  double autosave_ms = 1e30, whole_ms = 1e30;
  std::vector<std::string> texts;
  for (size_t k = 0; k + 1 < log.size(); ++k) texts.push_back(engine::session_op_text(log[k]));
  for (int r = 0; r < 3; ++r) {
    s2f::Timer t;
    if (!engine::session_file_write(autosave, log, 0, error)) return false;
    whole_ms = std::min(whole_ms, t.ms());
    s2f::Timer t2;
    texts.push_back(engine::session_op_text(log.back()));
    if (!s2f::write_file_atomically(autosave, engine::session_file_compose(texts, 0), error)) return false;
    autosave_ms = std::min(autosave_ms, t2.ms());
    texts.pop_back();
  }
  std::string written;
  if (!s2f::read_whole_file(autosave, written, error)) return false;
  std::remove(autosave.c_str());

  std::ostringstream tx;
  Json modes = Json::object();
  tx << "  stroke -> updated mesh, ms (recorded sessions, " << rounds - 1 << " timed replays; load "
     << fmt("%.2f", load) << ")\n";
  tx << "  mode        n   median    p99  | rasterise label/snap shape-fit networks bilinear     fit deform normals (medians)\n";
  for (const auto& [mode, st] : by_mode) {
    const double med = quantile(st.total, 0.5), p99 = quantile(st.total, 0.99);
    Json stage_ms = Json::object();
    const std::pair<const char*, const std::vector<double>*> stages[] = {
        {"rasterise", &st.rasterise}, {"label_snap", &st.label_snap}, {"shape_fit", &st.shape_fit},
        {"networks", &st.networks},   {"bilinear", &st.bilinear},     {"fit", &st.fit},
        {"deform", &st.deform},       {"normals", &st.normals}};
    std::string row;
    for (size_t k = 0; k < std::size(stages); ++k) {
      const double m = quantile(*stages[k].second, 0.5);
      stage_ms[stages[k].first] = fixed(m, 3);
      row += fmt(k == 1 ? "%11.2f" : "%9.2f", m);
    }
    modes[mode] = {{"n", st.total.size()}, {"median_ms", fixed(med, 3)}, {"p99_ms", fixed(p99, 3)},
                   {"stages_median_ms", stage_ms}};
    char line[160];
    std::snprintf(line, sizeof line, "  %-10s %3zu %8.2f %7.2f  |", mode.c_str(), st.total.size(), med, p99);
    tx << line << row << "\n";
  }
  out.json = {{"load_average", fixed(load, 2)}, {"rounds", rounds}, {"modes", modes},
              {"targets_ms", {{"initial_median", 8}, {"initial_p99", 16}, {"follow_up_median", 10}}},
              {"live", {{"posts", live.posted}, {"faces", live.computed}, {"dropped", live.dropped},
                        {"drawing_s", fixed(drawing_s, 3)}, {"faces_per_s", fixed(rate, 1)}}},
              {"autosave_at_cap", {{"strokes", log.size()}, {"bytes", written.size()}, {"ms", fixed(autosave_ms, 2)},
                                   {"whole_log_ms", fixed(whole_ms, 2)}}}};
  tx << "  targets: initial < 8 ms median, < 16 ms p99; follow-up < 10 ms median\n";
  tx << "  live: " << live.posted << " posts at 120 Hz over " << fmt("%.2f", drawing_s) << " s -> " << live.computed
     << " faces (" << fmt("%.1f", rate) << " per second), " << live.dropped << " stale requests dropped\n";
  tx << "  autosave at the cap: " << log.size() << " strokes, " << written.size() / 1024 << " kB written in "
     << fmt("%.2f", autosave_ms) << " ms (after every operation, flushed to disk; the whole log serialised afresh: "
     << fmt("%.2f", whole_ms) << " ms)\n";
  out.text = tx.str();
  return true;
}

// infer: one sketch to a face on one thread as `infer` runs it (PixelCNN,
// its snap pass and PixelShapeCNN: face_infer_staged without the
// distances), and with the fit to the drawing after it (`infer --fit`,
// engine/face_fit.h). Sketches: the hand-typed ones of docs/freehand and the
// renderer's sketches of the faces inferred from them.
bool bench_infer(const BenchOptions& opt, SectionResult& out, std::string& error) {
  const double load = load_average();
  engine::FaceInfer fi;
  engine::FaceFit fit;
  const std::string w = s2f::source_dir() + "/weights/";
  if (!engine::face_infer_load(engine::model_folder(""), w + "pixel_cnn.s2fw", w + "pixel_shape_cnn.s2fw", fi, error) ||
      !engine::face_fit_precompute(fi, fit, error))
    return false;
  std::vector<std::pair<std::string, geom::Image>> sketches;
  for (const char* name : {"smile", "long_open", "wide_frown"}) {
    geom::Image img;
    if (!engine::read_image(s2f::source_dir() + "/docs/freehand/" + name + ".png", 1, img, error)) return false;
    sketches.emplace_back(std::string(name), img);
  }
  geom::SketchRenderData rd;
  if (!geom::render_sketch_precompute(fi.model.V_template, fi.model.F, fi.handles, rd, error)) return false;
  for (size_t k = 0, n = sketches.size(); k < n; ++k) {
    engine::FaceInferResult r;
    if (!engine::face_infer(fi, sketches[k].second, r, error)) return false;
    geom::Image img;
    if (!geom::render_sketch(rd, r.V, geom::SketchOptions(), img, error)) return false;
    sketches.emplace_back(sketches[k].first + "_rendered", img);
  }
  std::ostringstream tx;
  Json cases = Json::array();
  tx << "  one sketch -> face on one thread, ms (" << opt.runs << " runs each; load " << fmt("%.2f", load) << ")\n";
  tx << "  sketch                 infer median    p99   cpu |  +fit median    p99   cpu | fit alone  trusted/points\n";
  std::vector<double> all_plain, all_fit, cpu_plain, cpu_fit;
  for (size_t k = 0; k < sketches.size(); ++k) {
    const geom::Image& sk = sketches[k].second;
    engine::FaceInferResult r;
    engine::FaceInferStages st;
    geom::SketchLines snapped;
    Eigen::MatrixXd U;
    engine::FaceFitReport rep;
    bool ok = true;
    std::string err;
    const Latency plain = measure([&] { ok = engine::face_infer_staged(fi, sk, false, r, st, &snapped, err) && ok; }, opt.runs);
    const Latency fitted = measure([&] {
      ok = engine::face_infer_staged(fi, sk, false, r, st, &snapped, err) &&
           engine::face_fit_drawing(fi, fit, sk, r, U, rep, err) && ok;
    }, opt.runs);
    const Latency alone = measure([&] { ok = engine::face_fit_drawing(fi, fit, sk, r, U, rep, err) && ok; }, opt.runs);
    if (!ok) return error = sketches[k].first + ": " + err, false;
    all_plain.push_back(plain.median_ms), all_fit.push_back(fitted.median_ms);
    cpu_plain.push_back(plain.cpu_median_ms), cpu_fit.push_back(fitted.cpu_median_ms);
    cases.push_back({{"sketch", sketches[k].first}, {"infer_median_ms", fixed(plain.median_ms, 3)},
                     {"infer_p99_ms", fixed(plain.p99_ms, 3)}, {"infer_cpu_median_ms", fixed(plain.cpu_median_ms, 3)},
                     {"infer_fit_median_ms", fixed(fitted.median_ms, 3)}, {"infer_fit_p99_ms", fixed(fitted.p99_ms, 3)},
                     {"infer_fit_cpu_median_ms", fixed(fitted.cpu_median_ms, 3)},
                     {"fit_median_ms", fixed(alone.median_ms, 3)}, {"fit_trusted", rep.trusted},
                     {"fit_points", rep.points}});
    char line[200];
    std::snprintf(line, sizeof line, "  %-22s %12.2f %6.2f %5.2f | %11.2f %6.2f %5.2f | %9.2f  %d/%d\n",
                  sketches[k].first.c_str(), plain.median_ms, plain.p99_ms, plain.cpu_median_ms, fitted.median_ms, fitted.p99_ms, fitted.cpu_median_ms, alone.median_ms,
                  rep.trusted, rep.points);
    tx << line;
  }
  const double mp = quantile(all_plain, 0.5), mf = quantile(all_fit, 0.5);
  const double cp = quantile(cpu_plain, 0.5), cf = quantile(cpu_fit, 0.5);
  // Each fit round's normal matrix A'A at a whole drawing's size (532 points,
  // every column of the fit), beside Eigen's symmetric rank update, which
  // the fit used before.
  const Eigen::MatrixXf A = fit.handle_linear.basis.topRows(532);
  volatile float sink = 0;  // keeps both products
  const auto [gram, eigen] = measure_ab([&] { sink = sink + geom::gram_matrix(A)(1, 0); },
                                        [&] {
                                          Eigen::MatrixXf G = Eigen::MatrixXf::Zero(A.cols(), A.cols());
                                          G.selfadjointView<Eigen::Lower>().rankUpdate(A.transpose());
                                          sink = sink + G(1, 0);
                                        },
                                        opt.runs);
  const char* level = simd_level_name(geom::gram_matrix_level());
  tx << "  a round's normal matrix A'A (" << A.rows() << " x " << A.cols() << "): gram_matrix (" << level << ") "
     << fmt("%.3f", gram.median_ms) << " ms, Eigen's rank update " << fmt("%.3f", eigen.median_ms) << " ms (x"
     << fmt("%.1f", eigen.median_ms / gram.median_ms) << ")\n";
  out.json = {{"load_average", fixed(load, 2)}, {"runs", opt.runs}, {"threads", 1}, {"cases", cases},
              {"normal_matrix",
               {{"rows", A.rows()}, {"cols", A.cols()}, {"level", level}, {"gram_matrix_median_ms", fixed(gram.median_ms, 4)},
                {"eigen_rank_update_median_ms", fixed(eigen.median_ms, 4)}}},
              {"median_of_medians_ms",
               {{"infer", fixed(mp, 3)}, {"infer_fit", fixed(mf, 3)}, {"infer_cpu", fixed(cp, 3)}, {"infer_fit_cpu", fixed(cf, 3)}}},
              {"target_ms", 10}};
  tx << "  median over sketches: infer " << fmt("%.2f", mp) << " ms (cpu " << fmt("%.2f", cp) << "), infer + fit "
     << fmt("%.2f", mf) << " ms (cpu " << fmt("%.2f", cf) << "); target: under 10 ms with the fit\n";
  out.text = tx.str();
  return true;
}

}  // namespace

const std::vector<Section>& bench_sections() {
  static const std::vector<Section> sections = {
      {"nn", bench_nn},
      {"deform", bench_deform_section},
      {"gesture", bench_gesture},
      {"engine", bench_engine},
      {"infer", bench_infer},
  };
  return sections;
}

}  // namespace s2f::bench
