// sketch2face render: the 256x256 binary sketch of a mesh (docs/system.md
// section 3), plus the tools behind the committed handle data and the docs
// pictures: --make-handles (weights/curve_handles.txt, docs/curve_handles.png)
// and --gallery (docs/sketch_gallery.png).
#include <cstdio>
#include <string>

#include "engine/face_model.h"
#include "engine/model_folder.h"
#include "engine/offline/db_build.h"
#include "engine/sketch_render.h"
#include "ui/cli/args.h"
#include "ui/cli/commands.h"
#include "ui/cli/json_out.h"

namespace s2f::cli {

namespace {

const char kHelp[] =
    "usage: sketch2face render MESH.obj -o SKETCH.png [--no-wrinkles] [--augment [--conventions] --seed S]\n"
    "                          [--handles FILE] [--ict DIR] [--json]\n"
    "       sketch2face render --make-handles OUT.txt [--picture OUT.png] [--ict DIR]\n"
    "       sketch2face render --gallery OUT.png [--handles FILE] [--ict DIR]\n"
    "       sketch2face render --shape-model [--model DIR] [--out DIR] [--modes OUT.txt] [--json]\n"
    "  Draws the 256x256 binary sketch of a mesh in template order (11,248 vertices):\n"
    "  silhouette and feature lines from the curve handles, wrinkle lines (suggestive\n"
    "  contours and the outer lip contour) unless --no-wrinkles. --augment adds view\n"
    "  noise, random line removal and stroke deformation, the same for the same --seed;\n"
    "  --conventions adds the drawing conventions training uses with --conventions\n"
    "  (face-only silhouette, no ears, nose base, single-line eyes and lips, creases,\n"
    "  nostrils, broken and overdrawn strokes, pen width 1-4 px); --convention NAME\n"
    "  draws that one alone (face_only, hairline, no_ears, nose_base, nostrils,\n"
    "  single_line_eyes, eye_creases, single_line_lips, broken, overdrawn,\n"
    "  misplaced, thin_pen, thick_pen, jaw_outline, extra_lines: pupils, double brows\n"
    "  and nasolabial folds, which training draws only with --extra-lines; rule_ears:\n"
    "  the ears where the common rule for drawing heads puts them, only with --rule-ears).\n"
    "  --make-handles generates the curve handles on the ICT template (and a picture of\n"
    "  them); --gallery writes meshes beside their plain and augmented sketches;\n"
    "  --shape-model builds the 2D shape-code model from the database in the model\n"
    "  folder (meshes.pack) into OUT/shape_model.bin (OUT defaults to the model\n"
    "  folder) and its mode matrices into\n"
    "  --modes (default weights/shape_modes.txt).\n"
    "  Handles default to weights/curve_handles.txt of the checkout.\n";

int make_handles(const Args& a) {
  std::string error;
  const std::string out = a.get("--make-handles");
  if (!output_writable(out, error) || (!a.get("--picture").empty() && !output_writable(a.get("--picture"), error)))
    return fail("render", error);
  long curves = 0, vertices = 0;
  if (!engine::curve_handles_make(a.get("--ict"), out, a.get("--picture"), curves, vertices, error))
    return fail("render", error);
  if (a.has("--json"))
    print_json({{"handles", out}, {"curves", curves}, {"vertices", vertices}});
  else
    std::printf("wrote %s: %ld curves, %ld vertices\n", out.c_str(), curves, vertices);
  return 0;
}

int gallery(const Args& a) {
  std::string error;
  engine::Image out;
  if (!output_writable(a.get("--gallery"), error)) return fail("render", error);
  const std::string handles = a.get("--handles", engine::default_handles_path());
  if (!engine::sketch_gallery_render(a.get("--ict"), handles, out, error))
    return fail("render", error, exit_for(error, {handles}));
  const std::string path = a.get("--gallery");
  if (!engine::write_image(path, out, error)) return fail("render", error);
  std::printf("wrote %s (rows: %s ...; columns: mesh, sketch, two augmented sketches)\n", path.c_str(), "neutral");
  return 0;
}

int shape_model(const Args& a) {
  std::string error;
  const std::string dir = engine::model_folder(a.get("--model"));
  engine::BuildOptions o;
  o.ict_dir = a.get("--ict");
  o.handles_path = a.get("--handles", engine::default_handles_path());
  o.shape_modes_path = a.get("--modes", engine::default_shape_modes_path());
  o.model_dir = a.get("--out", dir);
  if (!output_writable(o.model_dir + "/shape_model.bin", error) || !output_writable(o.shape_modes_path, error))
    return fail("render", error);
  engine::ShapeModelReport r;
  if (!engine::db_rebuild_shape_model(dir, o, r, error))
    return fail("render", error, exit_for(error, {o.handles_path, o.shape_modes_path}));
  const std::string& out = o.model_dir;
  const std::string& modes = o.shape_modes_path;
  if (a.has("--json"))
    print_json({{"shape_model", out + "/shape_model.bin"}, {"modes", modes}, {"coordinates", r.coordinates},
                {"r_id", r.r_id}, {"r_ex", r.r_ex}, {"seconds", json_fixed(r.seconds, 1)}});
  else
    std::printf("wrote %s/shape_model.bin and %s: %ld coordinates, %d x %d modes, %.1f s\n", out.c_str(),
                modes.c_str(), r.coordinates, r.r_id, r.r_ex, r.seconds);
  return 0;
}

}  // namespace

int cmd_render(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 1,
                  {"-o", "--seed", "--convention", "--handles", "--ict", "--make-handles", "--picture", "--gallery",
                   "--model", "--modes", "--out"},
                  {"--no-wrinkles", "--augment", "--conventions", "--json", "--help", "-h", "--shape-model"}, a,
                  error, 1))
    return fail("render", error, 2);
  if (a.has("--help") || a.has("-h")) return std::printf("%s", kHelp), 0;
  const int modes = int(a.values.count("--make-handles")) + int(a.values.count("--gallery")) + int(a.has("--shape-model"));
  if (modes > 1 || (modes == 1 && !a.positional.empty()))
    return fail("render", "give one of MESH.obj, --make-handles, --gallery, --shape-model", 2);
  if (a.values.count("--make-handles")) return make_handles(a);
  if (a.values.count("--gallery")) return gallery(a);
  if (a.has("--shape-model")) return shape_model(a);
  if (a.positional.size() != 1) return fail("render", "expected one MESH.obj (see --help)", 2);
  if (!a.values.count("-o")) return fail("render", "missing -o SKETCH.png", 2);
  long seed = 0;
  if (a.values.count("--seed") && !parse_int("--seed", a.get("--seed"), seed, error, 0, 1L << 40))
    return fail("render", error, 2);
  if (a.values.count("--seed") && !a.has("--augment"))
    return fail("render", "--seed only makes sense with --augment", 2);

  engine::MeshSketchOptions o;
  o.ict_dir = a.get("--ict");
  o.handles_path = a.get("--handles", engine::default_handles_path());
  o.wrinkles = !a.has("--no-wrinkles");
  o.augment = a.has("--augment");
  o.conventions = a.has("--conventions") || a.values.count("--convention");
  o.only_convention = a.get("--convention");
  if (o.conventions && !o.augment) return fail("render", "--conventions and --convention go with --augment", 2);
  o.seed = uint64_t(seed);
  engine::MeshSketch sk;
  const std::string out = a.get("-o");
  if (!output_writable(out, error)) return fail("render", error);
  if (!engine::mesh_sketch_render(a.positional[0], o, sk, error))
    return fail("render", error, exit_for(error, {a.positional[0], o.handles_path}));
  if (!engine::write_image(out, sk.sketch, error)) return fail("render", error);
  if (a.has("--json"))
    print_json({{"sketch", out}, {"width", sk.sketch.width}, {"height", sk.sketch.height}, {"lines", sk.lines},
                {"wrinkle_lines", sk.wrinkle_lines}, {"ink_pixels", sk.ink_pixels}, {"render_ms", json_fixed(sk.ms, 3)}});
  else
    std::printf("wrote %s: %ld lines (%ld wrinkle), %ld ink pixels, %.2f ms\n", out.c_str(), sk.lines,
                sk.wrinkle_lines, sk.ink_pixels, sk.ms);
  return 0;
}

}  // namespace s2f::cli
