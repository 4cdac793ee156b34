// sketch_bench: time to render one 256x256 sketch from a mesh (plain, with
// wrinkles, augmented) and to fit the 66-number shape code to a sketch's
// labelled curves, with the fit's 2D error on rendered sketches.
//
//   sketch_bench [--model DIR] [--faces N] [--runs R] [--json]
//
// Peers, measured in the same run: "no precompute" renders each sketch with
// a fresh render_sketch_precompute (what the precompute saves); the generic
// bilinear_fit (geom/face/bilinear_model.h) fits the same samples with the same
// number of rounds. Faces are ICT faces with identities drawn from a seed the
// database does not use, in the database's 25 expressions (held out).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "bench/json_figures.h"
#include "geom/sketch/curve_handles.h"
#include "geom/face/expressions.h"
#include "geom/face/ict_model.h"
#include "geom/sketch/render_sketch.h"
#include "base/rng.h"
#include "geom/sketch/shape_code.h"
#include "base/timer.h"
#include "base/source_dirs.h"

using namespace s2f;

namespace {

struct Stat {
  double median = 0, p99 = 0, mean = 0;
};

Stat stats(std::vector<double> v) {
  Stat s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.median = v[v.size() / 2];
  s.p99 = v[std::min(v.size() - 1, size_t(0.99 * double(v.size())))];
  for (double x : v) s.mean += x / double(v.size());
  return s;
}

geom::SketchLines handle_curves_only(const geom::SketchLines& lines) {
  geom::SketchLines out;
  for (const auto& l : lines)
    if (l.handle >= 0 && l.kind != geom::CurveKind::wrinkle) out.push_back(l);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string model_dir = s2f::binary_dir() + "/model";
  int n_faces = 50, runs = 5;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--model") && i + 1 < argc)
      model_dir = argv[++i];
    else if (!std::strcmp(argv[i], "--faces") && i + 1 < argc)
      n_faces = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--runs") && i + 1 < argc)
      runs = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--json"))
      json = true;
    else {
      std::fprintf(stderr, "usage: sketch_bench [--model DIR] [--faces N] [--runs R] [--json]\n");
      return 2;
    }
  }
  std::string dir, error;
  geom::IctModel ict;
  if (!geom::ict_locate("", dir, error) || !geom::ict_load(dir, ict, error)) {
    std::fprintf(stderr, "sketch_bench: %s\n", error.c_str());
    return 1;
  }
  const Eigen::MatrixXi F = geom::ict_template_faces(ict);
  const Eigen::MatrixXd V0 = ict.neutral.topRows(geom::kTemplateVertices).cast<double>();
  geom::CurveHandles h;
  if (!geom::read_curve_handles(s2f::source_dir() + "/weights/curve_handles.txt", F, h,
                          error)) {
    std::fprintf(stderr, "sketch_bench: %s\n", error.c_str());
    return 1;
  }
  const Timer t0;
  geom::SketchRenderData data;
  if (!geom::render_sketch_precompute(V0, F, h, data, error)) {
    std::fprintf(stderr, "sketch_bench: %s\n", error.c_str());
    return 1;
  }
  const double precompute_ms = t0.ms();

  // Held-out faces.
  const auto& recipes = geom::expression_recipes();
  std::vector<Eigen::MatrixXd> faces;
  Rng rng(424242);
  for (int f = 0; f < n_faces; ++f) {
    Eigen::VectorXd id(ict.n_identity);
    for (long k = 0; k < id.size(); ++k) id(k) = rng.normal();
    Eigen::VectorXd w;
    if (!geom::expression_weights(ict, recipes[size_t(f) % recipes.size()], w, error)) {
      std::fprintf(stderr, "sketch_bench: %s\n", error.c_str());
      return 1;
    }
    faces.push_back(geom::ict_synthesize(ict, id, w));
  }

  // Rendering.
  auto time_render = [&](const geom::SketchOptions& o) {
    std::vector<double> t;
    geom::Image sk;
    for (int r = 0; r < runs; ++r)
      for (size_t f = 0; f < faces.size(); ++f) {
        geom::SketchOptions oo = o;
        oo.seed = uint64_t(f * 131 + r);
        const Timer s;
        if (!geom::render_sketch(data, faces[f], oo, sk, error)) return Stat();
        t.push_back(s.ms());
      }
    return stats(t);
  };
  geom::SketchOptions plain, nowr, aug;
  nowr.wrinkles = false;
  aug.augment = true;
  const Stat r_plain = time_render(plain), r_nowr = time_render(nowr), r_aug = time_render(aug);
  std::vector<double> tp;
  for (size_t f = 0; f < std::min<size_t>(faces.size(), 10); ++f) {
    const Timer s;
    geom::SketchRenderData d;
    geom::Image sk;
    geom::render_sketch_precompute(V0, F, h, d, error);
    geom::render_sketch(d, faces[f], plain, sk, error);
    tp.push_back(s.ms());
  }
  const Stat r_peer = stats(tp);

  // Shape-code fit.
  geom::ShapeModel model;
  const std::string model_path = model_dir + "/shape_model.bin";
  const bool have_model = geom::read_shape_model(model_path, h, model, error);
  Stat fit_t, peer_t, err_plain, err_aug, err_peer;
  if (have_model) {
    std::vector<double> ft, pt, ep, ea, epp;
    for (size_t f = 0; f < faces.size(); ++f) {
      geom::SketchLines lines, alines;
      geom::sketch_handle_lines(h, faces[f], lines, error);
      geom::SketchOptions o;
      o.augment = true;
      o.wrinkles = false;
      o.seed = f;
      geom::sketch_lines(data, faces[f], o, alines, error);
      alines = handle_curves_only(alines);
      geom::ShapeFitResult res;
      for (int r = 0; r < runs; ++r) {
        const Timer s;
        geom::shape_code_fit(model, lines, res, error);
        ft.push_back(s.ms());
      }
      ep.push_back(res.rms_pixels);
      if (geom::shape_code_fit(model, alines, res, error)) ea.push_back(res.rms_pixels);
      // Peer: generic bilinear_fit over the same samples, same rounds, from the mean.
      Eigen::VectorXf t, present;
      geom::shape_samples(h, lines, t, present, error);
      std::vector<int> rows;
      for (long k = 0; k < present.size(); ++k)
        if (present(k) > 0) rows.push_back(int(k));
      const Eigen::VectorXi R = Eigen::Map<Eigen::VectorXi>(rows.data(), long(rows.size()));
      Eigen::VectorXf u, v;
      for (int r = 0; r < runs; ++r) {
        u = model.u_mean;
        v = model.v_mean;
        const Timer s;
        geom::bilinear_fit(model.bilinear, t, R, 4, 1e-4, u, v);
        pt.push_back(s.ms());
      }
      const Eigen::VectorXf fitted = geom::bilinear_eval(model.bilinear, u, v);
      epp.push_back(std::sqrt(double((fitted - t).squaredNorm()) / (double(t.size()) / 2)));
    }
    fit_t = stats(ft);
    peer_t = stats(pt);
    err_plain = stats(ep);
    err_aug = stats(ea);
    err_peer = stats(epp);
  }

  if (json) {
    using s2f::bench::fixed;
    s2f::bench::Json j = {
        {"faces", n_faces}, {"runs", runs}, {"precompute_ms", fixed(precompute_ms, 2)},
        {"render_ms",
         {{"plain_median", fixed(r_plain.median, 3)}, {"plain_p99", fixed(r_plain.p99, 3)},
          {"no_wrinkles_median", fixed(r_nowr.median, 3)}, {"augmented_median", fixed(r_aug.median, 3)},
          {"augmented_p99", fixed(r_aug.p99, 3)}, {"peer_no_precompute_median", fixed(r_peer.median, 3)},
          {"peer_ratio", fixed(r_peer.median / r_plain.median, 2)}}}};
    if (have_model) {
      j["fit_ms"] = {{"median", fixed(fit_t.median, 4)}, {"p99", fixed(fit_t.p99, 4)},
                     {"peer_bilinear_fit_median", fixed(peer_t.median, 4)},
                     {"peer_ratio", fixed(peer_t.median / fit_t.median, 2)}};
      j["fit_rms_px"] = {{"plain_mean", fixed(err_plain.mean, 3)}, {"plain_p99", fixed(err_plain.p99, 3)},
                         {"augmented_mean", fixed(err_aug.mean, 3)}, {"augmented_p99", fixed(err_aug.p99, 3)},
                         {"peer_plain_mean", fixed(err_peer.mean, 3)}};
    } else {
      j["fit"] = "no shape model at " + model_path;
    }
    std::printf("%s\n", s2f::bench::json_line(j).c_str());
    return 0;
  }
  std::printf("sketch_bench: %d held-out faces x %d runs, precompute %.1f ms\n", n_faces, runs,
              precompute_ms);
  std::printf("render (ms per 256x256 sketch)   median    p99\n");
  std::printf("  with wrinkles                 %7.3f %7.3f\n", r_plain.median, r_plain.p99);
  std::printf("  no wrinkles                   %7.3f %7.3f\n", r_nowr.median, r_nowr.p99);
  std::printf("  augmented                     %7.3f %7.3f\n", r_aug.median, r_aug.p99);
  std::printf("  peer: no precompute           %7.3f %7.3f   (%.1fx ours)\n", r_peer.median,
              r_peer.p99, r_peer.median / r_plain.median);
  if (!have_model) {
    std::printf("shape fit: skipped, %s (run sketch2face render --shape-model)\n", error.c_str());
    return 0;
  }
  std::printf("shape fit (ms)                   median    p99\n");
  std::printf("  shape_code_fit (4 rounds)     %7.4f %7.4f\n", fit_t.median, fit_t.p99);
  std::printf("  peer: bilinear_fit (4 rounds) %7.4f %7.4f   (%.1fx ours)\n", peer_t.median,
              peer_t.p99, peer_t.median / fit_t.median);
  std::printf("shape fit 2D error (RMS canvas px; 1 px = 1.11 mm)   mean     p99\n");
  std::printf("  rendered sketches                                %7.3f %7.3f\n", err_plain.mean,
              err_plain.p99);
  std::printf("  augmented sketches                               %7.3f %7.3f\n", err_aug.mean,
              err_aug.p99);
  std::printf("  peer bilinear_fit, rendered                      %7.3f\n", err_peer.mean);
  return 0;
}
