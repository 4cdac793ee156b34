#include "engine/pictures.h"

#include "engine/mesh_glb.h"

#include <cstring>

#include "geom/mesh/write_mesh.h"
#include "geom/sketch/rasterize_sketch.h"

namespace s2f::engine {

bool read_image(const std::string& path, int channels, Image& image, std::string& error) {
  return geom::read_png(path, channels, image, error);
}

bool write_image(const std::string& path, const Image& image, std::string& error) {
  return geom::write_png(path, image, error);
}

namespace {

bool ends_with(const std::string& path, const char* e) {
  const size_t n = std::strlen(e);
  return path.size() > n && path.compare(path.size() - n, n, e) == 0;
}

}  // namespace

bool face_mesh_format_known(const std::string& path, std::string& error) {
  for (const char* e : {".obj", ".ply", ".glb", ".gltf"})
    if (ends_with(path, e)) return true;
  error = path + ": unknown mesh format (use .obj, .ply, .glb or .gltf)";
  return false;
}

bool write_face_mesh(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                     std::string& error) {
  if (!face_mesh_format_known(path, error)) return false;
  if (ends_with(path, ".glb") || ends_with(path, ".gltf")) return write_face_glb(path, V, F, error);
  return geom::write_mesh(path, V, F, error);
}

Image shaded_view(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int width, int height,
                  const ShadedView& view) {
  return geom::render_shaded(V, F, width, height, view);
}

Image face_picture(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int cell) {
  Image pic(2 * cell, cell, 3, 255);
  ShadedView side;
  side.yaw_degrees = 60;
  geom::image_paste(geom::render_shaded(V, F, cell, cell), 0, 0, pic);
  geom::image_paste(geom::render_shaded(V, F, cell, cell, side), cell, 0, pic);
  return pic;
}

void paste_image(const Image& src, int x, int y, Image& dst) { geom::image_paste(src, x, y, dst); }

void draw_polyline(const Eigen::MatrixX2d& P, bool closed, double width, const uint8_t rgb[3], Image& image) {
  geom::rasterize_polyline(P, closed, width, image, rgb);
}

}  // namespace s2f::engine
