// sketch2face weights: look into a .s2fw file; make its int8 or bf16 version.
#include <cstdio>
#include <string>

#include "engine/model_folder.h"
#include "engine/offline/face_quantize.h"
#include "ui/cli/args.h"
#include "ui/cli/commands.h"

namespace s2f::cli {

namespace {

const char kHelp[] =
    "usage: sketch2face weights info FILE.s2fw\n"
    "       sketch2face weights quantize IN.s2fw -o OUT.s2fw [--calibration N] [--keep A,B]\n"
    "                                    [--clip mse|max] [--shape-path] [--model DIR] [--threads T]\n"
    "       sketch2face weights round IN.s2fw -o OUT.s2fw [--fc bf16|f16]\n"
    "  info: version, network kind, and every tensor with its dtype and shape.\n"
    "  quantize: the int8 version of a face network (docs/weights_format.md, int8\n"
    "  weights): conv and FC weights to int8 with one scale per output channel, and\n"
    "  one activation step per layer from the largest input the layer sees on N\n"
    "  training sketches (default 64; variant 0 of grid-split training models of the\n"
    "  network's data seed, never a test model). Layers reading the image (conv1)\n"
    "  or the shape code stay as they were, and so do the later FCs of the shape-code\n"
    "  path (u.shape2, ...: their 7-bit inputs cost the most accuracy) unless\n"
    "  --shape-path; --keep names more (e.g. u.out,v.out).\n"
    "  --clip: the activation step is the one (clip level 0.2 to 1 x the largest input)\n"
    "  with the least squared error on the calibration inputs (mse, default), or\n"
    "  largest / 127 (max: nothing clips).\n"
    "  round: every FC layer's weights stored as bf16 (default) or f16, rounded to\n"
    "  nearest; the rest as it was. Half the FC bytes, the part of a small network's\n"
    "  pass that waits on memory.\n"
    "  Cost: sketch2face eval --weights IN.s2fw,OUT.s2fw; speed: sketch2face bench --only nn.\n";

int info(const std::string& path) {
  std::string text, error;
  if (!engine::weights_describe(path, text, error)) return fail("weights", error, kExitBadInput);
  std::printf("%s", text.c_str());
  return 0;
}

// 0 when `in` is a weights file and `out` can be written, else the exit code
// (a refused input file is exit 3, like every command's).
int refuse_files(const std::string& in, const std::string& out) {
  std::string text, error;
  if (!engine::weights_describe(in, text, error)) return fail("weights", error, kExitBadInput);
  if (!output_writable(out, error)) return fail("weights", error);
  return 0;
}

int round(const std::string& in, const std::string& out, const std::string& fc) {
  if (fc != "bf16" && fc != "f16") return fail("weights", "--fc must be bf16 or f16", kExitUsage);
  if (const int rc = refuse_files(in, out)) return rc;
  std::string error;
  if (!engine::face_round_fc_to_file(in, out, fc == "bf16" ? nn::DType::bf16 : nn::DType::f16, error))
    return fail("weights", error);
  std::printf("%s: FC weights stored as %s\n", out.c_str(), fc.c_str());
  return 0;
}

}  // namespace

int cmd_weights(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 1, {"-o", "--calibration", "--keep", "--clip", "--model", "--threads", "--fc"}, {"--shape-path", "--help", "-h"}, a,
                  error, 2))
    return fail("weights", error, kExitUsage);
  if (a.has("--help") || a.has("-h")) return std::printf("%s", kHelp), 0;
  const std::string verb = a.positional.empty() ? "" : a.positional[0];
  if (a.positional.size() != 2 || (verb != "info" && verb != "quantize" && verb != "round"))
    return fail("weights", "expected 'info FILE', 'quantize IN -o OUT' or 'round IN -o OUT' (see --help)", kExitUsage);
  if (verb == "info") return info(a.positional[1]);

  const std::string out_path = a.get("-o");
  if (out_path.empty()) return fail("weights", verb + " needs -o OUT.s2fw", kExitUsage);
  if (verb == "round") return round(a.positional[1], out_path, a.get("--fc", "bf16"));
  engine::FaceQuantizeOptions o;
  long n = 64, threads = 2;
  if (a.values.count("--calibration") && !parse_int("--calibration", a.get("--calibration"), n, error, 1, 100000))
    return fail("weights", error, kExitUsage);
  if (a.values.count("--threads") && !parse_int("--threads", a.get("--threads"), threads, error, 1, 64))
    return fail("weights", error, kExitUsage);
  if (const int rc = refuse_files(a.positional[1], out_path)) return rc;
  o.keep = split_list(a.get("--keep"));
  const std::string clip = a.get("--clip", "mse");
  if (clip != "mse" && clip != "max") return fail("weights", "--clip must be mse or max", kExitUsage);
  o.clip = clip == "max" ? nn::QuantizeClip::max : nn::QuantizeClip::mse;
  o.shape_path = a.has("--shape-path");
  o.calibration = int(n);
  o.threads = int(threads);
  o.model_dir = engine::model_folder(a.get("--model"));
  o.progress = [](const std::string& s, bool final) {
    if (final) std::fprintf(stderr, "%s\n", s.c_str());
  };
  std::vector<nn::QuantizeLayer> report;
  if (!engine::face_quantize_to_file(a.positional[1], out_path, o, report, error)) return fail("weights", error);
  int int8 = 0;
  for (const auto& l : report) {
    if (l.int8)
      std::printf("  %-12s int8  input max %7.3f, step %.5f (clip at %.3f)\n", l.name.c_str(), l.input_max, l.step,
                  127 * l.step);
    else
      std::printf("  %-12s kept  %s\n", l.name.c_str(), l.why.c_str());
    int8 += l.int8;
  }
  std::printf("%s: %d of %zu layers int8, calibrated on %d training sketches\n", out_path.c_str(), int8, report.size(),
              o.calibration);
  return 0;
}

}  // namespace s2f::cli
