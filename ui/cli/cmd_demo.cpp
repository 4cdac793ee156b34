// sketch2face demo: the headless main job until the UI lands. Loads the built
// model, makes a face from the bilinear model, writes it as a mesh and a picture.
#include <cstdio>
#include <string>

#include "engine/face_model.h"
#include "engine/model_folder.h"
#include "engine/pictures.h"
#include "ui/cli/args.h"
#include "ui/cli/commands.h"
#include "ui/cli/json_out.h"

namespace s2f::cli {

namespace {

const char kHelp[] =
    "usage: sketch2face demo [--model DIR] [--out DIR] [--identity ROW] [--expression E] [--json]\n"
    "  Reconstructs one database face through the bilinear model (u = identity row\n"
    "  of the identity modes, v = expression row of the expression modes) and writes\n"
    "  OUT/demo_face.obj and OUT/demo_face.png (front and side view). OUT defaults to\n"
    "  the model folder.\n";

}  // namespace

int cmd_demo(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 1, {"--model", "--out", "--identity", "--expression"},
                  {"--json", "--help", "-h"}, a, error, 0))
    return fail("demo", error, 2);
  if (a.has("--help") || a.has("-h")) return std::printf("%s", kHelp), 0;
  const std::string dir = engine::model_folder(a.get("--model"));
  const std::string out = a.get("--out", dir);
  long row = 4 * 7 + 2, expr = 1;
  if ((a.values.count("--identity") && !parse_int("--identity", a.get("--identity"), row, error, 0, 1000000)) ||
      (a.values.count("--expression") && !parse_int("--expression", a.get("--expression"), expr, error, 0, 1000000)))
    return fail("demo", error, 2);
  if (!output_folder_writable(out, error) || !output_writable(out + "/demo_face.obj", error) ||
      !output_writable(out + "/demo_face.png", error))
    return fail("demo", error);
  engine::FaceModel model;
  if (!engine::face_model_load(dir, model, error)) return fail("demo", error);
  const auto& b = model.bilinear;
  if (row < 0 || row >= b.mode_id.rows() || expr < 0 || expr >= b.mode_ex.rows())
    return fail("demo", "identity row must be 0.." + std::to_string(b.mode_id.rows() - 1) +
                            ", expression 0.." + std::to_string(b.mode_ex.rows() - 1), 2);
  const Eigen::VectorXf u = b.mode_id.row(row).transpose().cast<float>();
  const Eigen::VectorXf v = b.mode_ex.row(expr).transpose().cast<float>();
  const Eigen::MatrixXd V = engine::face_model_vertices(model, u, v);
  const std::string mesh_path = out + "/demo_face.obj", png_path = out + "/demo_face.png";
  if (!engine::write_face_mesh(mesh_path, V, model.F, error)) return fail("demo", error);
  if (!engine::write_image(png_path, engine::face_picture(V, model.F, 256), error)) return fail("demo", error);
  if (a.has("--json"))
    print_json({{"mesh", mesh_path}, {"picture", png_path}, {"vertices", long(V.rows())}, {"triangles", long(model.F.rows())}});
  else
    std::printf("wrote %s and %s\n", mesh_path.c_str(), png_path.c_str());
  return 0;
}

}  // namespace s2f::cli
