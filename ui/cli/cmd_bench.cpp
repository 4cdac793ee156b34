// sketch2face bench: speed figures, one section per subsystem.
//
//   sketch2face bench [--json] [--only nn] [--runs N] [--isa scalar|avx2|avx512]
//
// A section is a function filling one JSON object and a human table; add one
// by writing bench_<name>() and a row in kSections (the deform section goes
// beside nn). Peers (libtorch, OpenCV dnn) run in bench/nn_peers, never here.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "geom/deform_bench.h"
#include "nn/bench_cases.h"
#include "nn/net.h"
#include "nn/peak.h"
#include "ui/cli/args.h"
#include "ui/cli/commands.h"

namespace s2f::cli {

namespace {

struct bench_options {
  bool json = false;
  long runs = 200;
  std::string isa;  // empty: the dispatcher's choice
};

// One section's result: a JSON object body and human-readable lines.
struct section_result {
  std::string json;
  std::string text;
};

struct latency {
  double median_ms, p99_ms, min_ms;
  double cpu_median_ms;  // calling thread's CPU time: the latency without other processes
};                       // (meaningful for 1-thread cases only)

double thread_cpu_ms() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

latency measure(const std::function<void()>& fn, long runs) {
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

// nn: batch-1 latency of the benchmark networks on random seeded weights.
bool bench_nn(const bench_options& opt, section_result& out, std::string& error) {
  using namespace s2f::nn;
  const kernels* k = &kernels_best();
  if (!opt.isa.empty()) {
    isa want = opt.isa == "scalar" ? isa::scalar : opt.isa == "avx2" ? isa::avx2 : isa::avx512;
    if (opt.isa != "scalar" && opt.isa != "avx2" && opt.isa != "avx512") {
      error = "--isa must be scalar, avx2 or avx512";
      return false;
    }
    k = kernels_for(want);
    if (!k) {
      error = "this CPU cannot run --isa " + opt.isa;
      return false;
    }
  }
  const isa peak_isa = k->isa == isa::scalar ? kernels_best().isa : k->isa;
  const double load = load_average();
  const double peak1 = fma_peak_gflops(peak_isa, 1), peak2 = fma_peak_gflops(peak_isa, 2);
  std::ostringstream js, tx;
  js << "{\"isa\":\"" << isa_name(k->isa) << "\",\"runs\":" << opt.runs << ",\"load_average\":" << fmt("%.2f", load)
     << ",\"fma_peak_gflops\":{\"1\":" << fmt("%.1f", peak1) << ",\"2\":" << fmt("%.1f", peak2) << "},\"cases\":[";
  tx << "nn (" << isa_name(k->isa) << ", " << opt.runs << " runs, FMA peak " << fmt("%.1f", peak1)
     << " GFLOP/s on 1 thread, " << fmt("%.1f", peak2) << " on 2; load average " << fmt("%.2f", load) << ")\n";
  tx << "  network                     threads  fc     median ms   p99 ms   GFLOP/s  % peak   cpu ms\n";
  auto img = bench_image(256);
  auto shape = bench_shape_code(66);
  std::vector<float> ref_out;  // f32 full-width outputs, to measure the bf16 loss
  std::unique_ptr<net> n;
  std::string built;
  bool first = true;
  for (const bench_case& c : bench_cases()) {
    const std::string key = c.name + dtype_name(c.fc_type);
    if (key != built) {
      n.reset();
      weights_builder b;
      net_config_random_weights(c.config, kBenchSeed, c.fc_type, b);
      std::vector<uint8_t> image = weights_serialize(b);
      b = weights_builder();
      weights_file f;
      n = std::make_unique<net>();
      if (!weights_parse(image.data(), image.size(), {}, f, error) || !net_build(f, *k, {}, *n, error))
        return false;
      built = key;
    }
    std::unique_ptr<thread_pool> pool;
    if (c.threads > 1) pool = std::make_unique<thread_pool>(c.threads);
    latency l = measure([&] { net_forward(*n, img.data(), shape.data(), pool.get()); }, opt.runs);
    std::vector<float> outv;
    for (auto& br : n->config.branches) {
      int cnt = 0;
      const float* o = net_output(*n, br.name, &cnt);
      outv.insert(outv.end(), o, o + cnt);
    }
    double err = -1;
    if (c.name == "pixel_shape_cnn_full" && c.fc_type == dtype::f32) ref_out = outv;
    if (c.name == "pixel_shape_cnn_full_bf16" && ref_out.size() == outv.size()) {
      double num = 0, den = 0;
      for (size_t i = 0; i < outv.size(); ++i)
        num += (outv[i] - ref_out[i]) * double(outv[i] - ref_out[i]), den += double(ref_out[i]) * ref_out[i];
      err = num / den;
    }
    const double gflops = n->flops / (l.median_ms * 1e6);
    const double peak = c.threads > 1 ? peak2 : peak1;
    js << (first ? "" : ",") << "{\"name\":\"" << c.name << "\",\"threads\":" << c.threads
       << ",\"fc_dtype\":\"" << dtype_name(c.fc_type) << "\",\"gflop\":" << fmt("%.4f", n->flops * 1e-9)
       << ",\"median_ms\":" << fmt("%.3f", l.median_ms) << ",\"p99_ms\":" << fmt("%.3f", l.p99_ms)
       << ",\"min_ms\":" << fmt("%.3f", l.min_ms) << ",\"cpu_median_ms\":" << fmt("%.3f", l.cpu_median_ms)
       << ",\"gflops\":" << fmt("%.2f", gflops)
       << ",\"peak_share\":" << fmt("%.3f", peak > 0 ? gflops / peak : 0);
    if (err >= 0) js << ",\"output_nmse_vs_f32\":" << fmt("%.3g", err);
    js << "}";
    first = false;
    char line[200];
    std::snprintf(line, sizeof line, "  %-27s %7d  %-5s %10.3f %8.3f %9.1f %6.1f%% %8s\n", c.name.c_str(),
                  c.threads, dtype_name(c.fc_type), l.median_ms, l.p99_ms, gflops,
                  peak > 0 ? 100 * gflops / peak : 0.0,
                  c.threads == 1 ? fmt("%.3f", l.cpu_median_ms).c_str() : "-");
    tx << line;
    if (err >= 0) tx << "    bf16 FC weights: output nMSE vs f32 " << fmt("%.3g", err) << "\n";
  }
  js << "]}";
  out.json = js.str();
  out.text = tx.str();
  return true;
}

// deform: prefactored Laplacian handle deformation on the ICT template
// (geom/deform_bench.h; CHOLMOD and CGAL peers run in bench/deform_peers).
bool bench_deform_section(const bench_options& opt, section_result& out, std::string& error) {
  DeformBenchResult r;
  if (!bench_deform("", int(std::min(opt.runs, 50L)), r, error)) return false;
  out.json = bench_deform_json(r);
  out.text = bench_deform_text(r);
  return true;
}

struct section {
  const char* name;
  bool (*run)(const bench_options&, section_result&, std::string&);
};

const section kSections[] = {
    {"nn", bench_nn},
    {"deform", bench_deform_section},
};

void print_help() {
  std::printf(
      "usage: sketch2face bench [--json] [--only SECTION] [--runs N] [--isa scalar|avx2|avx512]\n"
      "Speed figures per subsystem (sections:");
  for (const section& s : kSections) std::printf(" %s", s.name);
  std::printf(
      ").\n  --json   one JSON object on stdout, a key per section\n"
      "  --only   run one section\n  --runs   timed runs per case (default 200, at least 10)\n"
      "  --isa    force the nn kernel set (default: the best this CPU has)\n"
      "Peers (libtorch, OpenCV dnn): bench/run_nn.sh\n");
}

}  // namespace

int cmd_bench(int argc, char** argv) {
  Args args;
  std::string error;
  if (!parse_args(argc, argv, 1, {"--only", "--runs", "--isa"}, {"--json", "--help", "-h"}, args, error))
    return fail("bench", error, 2);
  if (args.has("--help") || args.has("-h")) {
    print_help();
    return 0;
  }
  if (!args.positional.empty()) return fail("bench", "unexpected argument '" + args.positional[0] + "'", 2);
  bench_options opt;
  opt.json = args.has("--json");
  opt.isa = args.get("--isa");
  if (args.values.count("--runs")) {
    if (!parse_int("--runs", args.get("--runs"), opt.runs, error)) return fail("bench", error, 2);
    if (opt.runs < 10 || opt.runs > 100000) return fail("bench", "--runs must be in 10..100000", 2);
  }
  const std::string only = args.get("--only");
  bool known = only.empty();
  for (const section& s : kSections) known = known || only == s.name;
  if (!known) return fail("bench", "unknown section '" + only + "' (see --help)", 2);
  std::string js = "{";
  for (const section& s : kSections) {
    if (!only.empty() && only != s.name) continue;
    section_result r;
    if (!s.run(opt, r, error)) return fail("bench", std::string(s.name) + ": " + error);
    js += (js.size() > 1 ? "," : "") + std::string("\"") + s.name + "\":" + r.json;
    if (!opt.json) std::fputs(r.text.c_str(), stdout);
  }
  if (opt.json) std::printf("%s}\n", js.c_str());
  return 0;
}

}  // namespace s2f::cli
