// Sketches of meshes for tools and docs (`sketch2face render`): a mesh's
// 256 x 256 sketch, the curve handles generated on the ICT template with
// their picture, and the sketch gallery of the README.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "engine/pictures.h"

namespace s2f::engine {

struct MeshSketchOptions {
  std::string ict_dir;       // empty: ICT_FACEKIT_DIR, then ../shared/ict-facekit
  std::string handles_path;  // curve handles (default_handles_path())
  bool wrinkles = true;      // suggestive contours and the outer lip contour
  bool augment = false;      // view noise, line removal, stroke deformation
  uint64_t seed = 0;         // augmentation seed
  bool conventions = false;  // with augment: drawing conventions (as training with --conventions)
};

struct MeshSketch {
  Image sketch;  // 256 x 256 grey
  long lines = 0, wrinkle_lines = 0, ink_pixels = 0;
  double ms = 0;  // line extraction and rasterisation
};

// The sketch of an OBJ mesh in template order (11,248 vertices).
bool mesh_sketch_render(const std::string& mesh_path, const MeshSketchOptions& options, MeshSketch& out,
                        std::string& error);

// Generates the curve handles on the ICT template and writes them to
// `out_path` (weights/curve_handles.txt), with a picture of them over the
// shaded template when `picture_path` is not empty.
bool curve_handles_make(const std::string& ict_dir, const std::string& out_path, const std::string& picture_path,
                        long& curves, long& vertices, std::string& error);

// Six ICT faces (rows: neutral and five random identities with named
// expressions), each beside its plain and two augmented sketches.
bool sketch_gallery_render(const std::string& ict_dir, const std::string& handles_path, Image& out,
                           std::string& error);

}  // namespace s2f::engine
