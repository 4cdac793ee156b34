// The 3D face behind a small interface (style.md, Polyscope's way): the GL
// renderer is what users see (renderer_gl.cpp); the tests use a mock that
// records what it was given, so the UI logic runs without a display.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

struct ImDrawList;
struct ImDrawCmd;

namespace s2f::desktop {

// Orbit camera around the face.
struct Camera {
  float yaw = 0, pitch = 0;      // degrees
  float distance = 46;           // centimetres from the target
  float pan_x = 0, pan_y = 0;    // target offset (cm, screen axes)
};
void camera_orbit(Camera& c, float dx_px, float dy_px);
void camera_pan(Camera& c, float dx_px, float dy_px, float view_height_px);
void camera_zoom(Camera& c, float wheel);

struct DrawOptions {
  bool wireframe = false;
  bool colour_map = false;   // the per-vertex scalars as colours
  bool handles = true;       // the curve handles as lines on the surface
};

class FaceRenderer {
 public:
  virtual ~FaceRenderer() = default;
  // Mesh and normals (#V by 3), triangles (#F by 3). Called when the face changes.
  virtual void set_mesh(const Eigen::MatrixXd& V, const Eigen::MatrixXd& N, const Eigen::MatrixXi& F) = 0;
  // #V values in [0, 1] for the colour map.
  virtual void set_scalars(const std::vector<float>& s) = 0;
  // Vertex ids drawn as polylines (curve handles) and as points (marked handles).
  virtual void set_lines(const std::vector<std::vector<int>>& polylines) = 0;
  virtual void set_points(const std::vector<int>& vertices) = 0;
  // Renders into an offscreen image of w x h; returns its texture (ImTextureID), 0 for none.
  virtual uintptr_t draw(int w, int h, const Camera& c, const DrawOptions& o) = 0;
  // The face as the canvas sees it in refinement (what the strokes edit): the
  // orthographic view at `yaw` (degrees, ortho_view's convention) with the
  // canvas's mapping (project_to_canvas: canvas point = 128 + 9 x, 128 - 9 (y - 2)
  // on 256 x 256), shaded pale on the paper's colour, into a w x h image whose
  // first row is the canvas's bottom (like draw's). Returns its texture, 0 for none.
  virtual uintptr_t draw_canvas_view(int w, int h, double yaw) = 0;
  // The picture to trace under the canvas's strokes, w x h RGB bytes, top row
  // first (engine::ReferenceImage); replaces the one before. Returns its
  // texture, 0 for none (w or h 0 removes it).
  virtual uintptr_t set_reference(const uint8_t* /*rgb*/, int /*w*/, int /*h*/) { return 0; }
  // A Dear ImGui draw callback (ImDrawCallback) that turns blending off for
  // the opaque quads after it (the canvas paper, the 3D image): software GL
  // pays for every blended pixel. Null: none.
  virtual void (*opaque_callback())(const ImDrawList*, const ImDrawCmd*) { return nullptr; }
};

// The GL 3.3 core renderer (needs a current context); null with `error` when
// its shaders do not build.
std::unique_ptr<FaceRenderer> make_gl_renderer(std::string& error);

}  // namespace s2f::desktop
