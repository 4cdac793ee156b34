// sketch2face faces sample: new ICT faces for drawings made outside the
// project (docs/independent_faces.md).
#include <cstdio>
#include <string>
#include <sys/stat.h>

#include "engine/offline/face_sets.h"
#include "ui/cli/args.h"
#include "ui/cli/commands.h"
#include "ui/cli/json_out.h"

namespace s2f::cli {

namespace {

const char kHelp[] =
    "usage: sketch2face faces sample -o faces.json [--seed S] [--first K] [--count N]\n"
    "                                [--strong-fraction F] [--recipe-fraction F] [--max-blendshapes M]\n"
    "                                [--meshes DIR] [--ict DIR] [--threads T] [--json]\n"
    "  Faces K .. K+N-1 of the face stream S, drawn afresh from the ICT model\n"
    "  (geom/face/face_sample.h): identity weights N(0, 1), or stronger for a\n"
    "  fraction F of them; expressions as random mixtures of 1 to M blendshapes\n"
    "  (a fraction of named recipes with --recipe-fraction); some exaggerated.\n"
    "  Writes per face its ICT identity and expression weights, sigma and\n"
    "  exaggeration, and what a drawer may know: the 68 Multi-PIE landmarks and\n"
    "  the frontal outline in canvas pixels, with the canvas convention in the\n"
    "  header. --meshes writes each face's mesh as DIR/<id>.obj.\n"
    "  Defaults: the committed set's (S 7001, K 0, N 60, F 0.25, recipes 0, M 3).\n";

}  // namespace

int cmd_faces(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help") return std::printf("%s", kHelp), argc < 2 ? 2 : 0;
  if (std::string(argv[1]) != "sample") return fail("faces", "unknown subcommand '" + std::string(argv[1]) + "' (see --help)", 2);
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 2,
                  {"-o", "--seed", "--first", "--count", "--strong-fraction", "--recipe-fraction",
                   "--max-blendshapes", "--meshes", "--ict", "--threads"},
                  {"--json", "--help"}, a, error, 0))
    return fail("faces sample", error, kExitUsage);
  if (a.has("--help")) return std::printf("%s", kHelp), 0;
  geom::FaceSampleSpec spec;
  spec.seed = engine::kIndependentFacesSeed;
  spec.strong_fraction = 0.25, spec.recipe_fraction = 0, spec.max_blendshapes = 3;
  long seed = long(spec.seed), first = 0, count = 60, max_bs = spec.max_blendshapes, threads = 2;
  double strong = spec.strong_fraction, recipe = spec.recipe_fraction;
  if ((a.values.count("--seed") && !parse_int("--seed", a.get("--seed"), seed, error, 0, 2147483647L)) ||
      (a.values.count("--first") && !parse_int("--first", a.get("--first"), first, error, 0, 100000000L)) ||
      (a.values.count("--count") && !parse_int("--count", a.get("--count"), count, error, 1, 10000)) ||
      (a.values.count("--max-blendshapes") &&
       !parse_int("--max-blendshapes", a.get("--max-blendshapes"), max_bs, error, 1, 53)) ||
      (a.values.count("--threads") && !parse_int("--threads", a.get("--threads"), threads, error, 1, 64)) ||
      (a.values.count("--strong-fraction") && !parse_float("--strong-fraction", a.get("--strong-fraction"), strong, error)) ||
      (a.values.count("--recipe-fraction") && !parse_float("--recipe-fraction", a.get("--recipe-fraction"), recipe, error)))
    return fail("faces sample", error, kExitUsage);
  if (strong < 0 || strong > 1 || recipe < 0 || recipe + spec.neutral_fraction > 1)
    return fail("faces sample", "--strong-fraction must be in [0, 1] and --recipe-fraction in [0, 0.92]", kExitUsage);
  if (!a.values.count("-o")) return fail("faces sample", "missing -o (see --help)", kExitUsage);
  const std::string out = a.get("-o"), meshes = a.get("--meshes");
  if (!output_writable(out, error)) return fail("faces sample", error);
  if (!meshes.empty()) {
    struct stat st;
    if (::stat(meshes.c_str(), &st) != 0 && ::mkdir(meshes.c_str(), 0777) != 0)
      return fail("faces sample", "--meshes: cannot make " + meshes);
    if (!output_writable(meshes + "/face_check.obj", error)) return fail("faces sample", "--meshes: " + error);
  }
  spec.seed = uint64_t(seed), spec.strong_fraction = strong, spec.recipe_fraction = recipe;
  spec.max_blendshapes = int(max_bs);
  engine::FaceSet set;
  if (!engine::face_set_sample(a.get("--ict"), spec, first, int(count), int(threads), meshes, set, error) ||
      !engine::face_set_write(out, set, error))
    return fail("faces sample", error);
  int strong_n = 0, exaggerated = 0;
  for (const auto& f : set.faces) strong_n += f.sample.sigma != 1.0, exaggerated += f.sample.exaggeration != 1.0;
  if (a.has("--json")) {
    print_json({{"out", out}, {"seed", seed}, {"first", first}, {"faces", set.faces.size()}, {"strong", strong_n},
                {"exaggerated", exaggerated}});
    return 0;
  }
  std::printf("%s: %zu faces of stream %ld from %ld (%d strong, %d exaggerated)%s%s\n", out.c_str(), set.faces.size(),
              seed, first, strong_n, exaggerated, meshes.empty() ? "" : "; meshes in ", meshes.c_str());
  return 0;
}

}  // namespace s2f::cli
