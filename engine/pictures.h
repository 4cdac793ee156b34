// Images and meshes as front ends see them: the engine's image type, PNG and
// mesh files, shaded views of a face, and the composed pictures the CLI and
// the docs show. Front ends use these instead of reaching into geom/.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "geom/mesh/image.h"
#include "geom/mesh/render_shaded.h"

namespace s2f::engine {

using geom::Image;       // 8-bit, 1 (grey) or 3 (RGB) channels, row-major
using geom::ShadedView;  // camera of a shaded view (yaw, centre, scale)

// PNG files; `channels` 1 reads grey, 3 RGB.
bool read_image(const std::string& path, int channels, Image& image, std::string& error);
bool write_image(const std::string& path, const Image& image, std::string& error);
// A mesh (#V by 3, #F by 3) with per-vertex normals, OBJ, PLY or glTF
// (.glb binary or .gltf JSON, engine/mesh_glb.h) by extension; written
// atomically. Any other extension is refused with the four named.
bool write_face_mesh(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                     std::string& error);
// True when write_face_mesh takes `path`'s extension; else false, `error` naming the four.
bool face_mesh_format_known(const std::string& path, std::string& error);

// A shaded view of a mesh, width x height RGB.
Image shaded_view(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int width, int height,
                  const ShadedView& view = {});
// The face from the front and from the side (yaw 60), each cell x cell.
Image face_picture(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int cell = 256);
void paste_image(const Image& src, int x, int y, Image& dst);
// A polyline (#P by 2 pixel points) `width` px wide in colour `rgb`.
void draw_polyline(const Eigen::MatrixX2d& P, bool closed, double width, const uint8_t rgb[3], Image& image);

}  // namespace s2f::engine
