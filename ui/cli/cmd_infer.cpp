// sketch2face infer: a sketch PNG to a face mesh through the shipped networks.
#include <cstdio>
#include <string>

#include "engine/face_eval.h"
#include "engine/model_folder.h"
#include "geom/render_shaded.h"
#include "geom/write_mesh.h"
#include "ui/cli/args.h"
#include "ui/cli/commands.h"

namespace s2f::cli {

namespace {

const char kHelp[] =
    "usage: sketch2face infer SKETCH.png -o FACE.obj [--picture FACE.png] [--model DIR]\n"
    "                         [--pixel FILE] [--shape FILE] [--pixel-only] [--json]\n"
    "  SKETCH.png: 256 x 256, dark lines on white, in the canvas convention of\n"
    "  docs/system.md. Freehand lines carry no labels, so the shape code comes from a\n"
    "  first pass: PixelCNN (--pixel, default weights/pixel_cnn.s2fw) gives a face,\n"
    "  its curve handles are projected and encoded as the shape code, and\n"
    "  PixelShapeCNN (--shape, default weights/pixel_shape_cnn.s2fw) reads the sketch\n"
    "  with that code. --pixel-only stops after the first pass. FACE.obj is in the\n"
    "  template's vertex order (ICT centimetres); --picture draws the sketch beside\n"
    "  the face seen from the front and from the side.\n";

std::string weights_path(const char* name) { return std::string(S2F_SOURCE_DIR) + "/weights/" + name; }

}  // namespace

int cmd_infer(int argc, char** argv) {
  Args a;
  std::string error;
  if (!parse_args(argc, argv, 1, {"-o", "--out", "--picture", "--model", "--pixel", "--shape"},
                  {"--pixel-only", "--json", "--help"}, a, error))
    return fail("infer", error, 2);
  if (a.has("--help")) return std::printf("%s", kHelp), 0;
  if (a.positional.size() != 1) return fail("infer", "give one sketch PNG (see --help)", 2);
  const std::string out = a.get("-o", a.get("--out"));
  if (out.empty()) return fail("infer", "give the output mesh with -o FACE.obj", 2);
  Image sketch;
  if (!read_png(a.positional[0], 1, sketch, error)) return fail("infer", error, 2);
  if (sketch.width != kSketchSize || sketch.height != kSketchSize)
    return fail("infer", a.positional[0] + ": sketch must be 256 x 256, got " + std::to_string(sketch.width) + " x " +
                             std::to_string(sketch.height), 2);
  std::vector<float> x(size_t(kSketchSize) * kSketchSize);
  engine::sketch_image_input(sketch, x.data());
  long ink = 0;
  for (float f : x) ink += f > 0;
  if (ink < 50) return fail("infer", a.positional[0] + ": the sketch is (nearly) empty: " + std::to_string(ink) + " ink pixels", 2);

  engine::FaceModel model;
  const std::string dir = engine::model_folder(a.get("--model"));
  if (!engine::face_model_load(dir, model, error)) return fail("infer", error);
  CurveHandles handles;
  ShapeModel shape;
  const bool two_pass = !a.has("--pixel-only");
  if (two_pass && (!read_curve_handles(engine::default_handles_path(), model.F, handles, error) ||
                   !read_shape_model(dir + "/shape_model.bin", handles, shape, error)))
    return fail("infer", error);
  engine::FaceRegressor pixel, full;
  if (!engine::face_regressor_load(a.get("--pixel", weights_path("pixel_cnn.s2fw")), 1, pixel, error))
    return fail("infer", error);
  if (pixel.shape()) return fail("infer", pixel.path + " needs a shape code; --pixel takes a PixelCNN", 2);
  Eigen::VectorXf u, v;
  if (!engine::face_regress(pixel, x.data(), nullptr, u, v, error)) return fail("infer", error);
  double fit_rms = -1;
  if (two_pass) {
    if (!engine::face_regressor_load(a.get("--shape", weights_path("pixel_shape_cnn.s2fw")), 1, full, error))
      return fail("infer", error);
    const Eigen::MatrixXd V1 = engine::vertices_from_coords(bilinear_eval(model.bilinear, u, v).data(), model.V_template.rows());
    SketchLines lines;
    ShapeFitResult fit;
    if (!sketch_handle_lines(handles, V1, lines, error) || !shape_code_fit(shape, lines, fit, error))
      return fail("infer", error);
    fit_rms = fit.rms_pixels;
    if (!engine::face_regress(full, x.data(), fit.code.data(), u, v, error)) return fail("infer", error);
  }
  const Eigen::VectorXf g = bilinear_eval(model.bilinear, u, v);
  const Eigen::MatrixXd V = engine::vertices_from_coords(g.data(), model.V_template.rows());
  if (!write_mesh(out, V, model.F, error)) return fail("infer", error);
  const std::string pic = a.get("--picture");
  if (!pic.empty()) {
    Image img(768, 256, 3, 255);  // the sketch, the face from the front and from the side
    image_paste(sketch, 0, 0, img);
    ShadedView view;
    image_paste(render_shaded(V, model.F, 256, 256, view), 256, 0, img);
    view.yaw_degrees = 60;
    image_paste(render_shaded(V, model.F, 256, 256, view), 512, 0, img);
    if (!write_png(pic, img, error)) return fail("infer", error);
  }
  if (a.has("--json"))
    std::printf("{\"out\": \"%s\", \"networks\": \"%s\", \"shape_fit_rms_px\": %.3f}\n", out.c_str(),
                two_pass ? "pixel_cnn -> shape code -> pixel_shape_cnn" : "pixel_cnn", fit_rms);
  else
    std::printf("wrote %s (%s)\n", out.c_str(), two_pass ? "PixelCNN, then PixelShapeCNN with its shape code" : "PixelCNN");
  return 0;
}

}  // namespace s2f::cli
