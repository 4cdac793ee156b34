// The GL 3.3 core face renderer: one vertex buffer (position, normal, colour
// map scalar), the triangles, the curve handles as lines and the marked
// handles as points, drawn into an offscreen texture that the window shows
// as an image in the 3D pane; in refinement a second target holds the face
// as the canvas sees it (orthographic, pale) under the handles. Core functions
// come straight from the GL library (libOpenGL exports them), so no extension
// loader is needed.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <imgui.h>

#include "ui/desktop/renderer.h"

namespace s2f::desktop {

namespace {

const char* kVertex = R"(#version 330 core
layout(location = 0) in vec3 pos;
layout(location = 1) in vec3 nrm;
layout(location = 2) in float scalar;
uniform mat4 mvp;
uniform mat4 mv;
out vec3 n_eye;
out float s;
void main() {
  n_eye = mat3(mv) * nrm;
  s = scalar;
  gl_Position = mvp * vec4(pos, 1.0);
})";

// Two lights in eye space; flat colour for lines and points (mode 1).
const char* kFragment = R"(#version 330 core
in vec3 n_eye;
in float s;
uniform int mode;        // 0 shaded, 1 flat colour
uniform int colour_map;  // 1: colour by the scalar
uniform vec3 flat_colour;
uniform float fade;      // towards the canvas paper (0: none)
out vec4 colour;
vec3 ramp(float t) {
  t = clamp(t, 0.0, 1.0);
  vec3 a = vec3(0.80, 0.80, 0.83), b = vec3(1.0, 0.72, 0.20), c = vec3(0.85, 0.10, 0.10);
  return t < 0.5 ? mix(a, b, t * 2.0) : mix(b, c, t * 2.0 - 1.0);
}
void main() {
  if (mode == 1) { colour = vec4(flat_colour, 1.0); return; }
  vec3 n = normalize(n_eye);
  if (!gl_FrontFacing) n = -n;
  float d = max(dot(n, normalize(vec3(0.3, 0.4, 1.0))), 0.0) * 0.75 + max(dot(n, normalize(vec3(-0.6, 0.2, 0.5))), 0.0) * 0.25;
  vec3 base = colour_map == 1 ? ramp(s) : vec3(0.86, 0.78, 0.72);
  colour = vec4(mix(base * (0.22 + 0.78 * d), vec3(0.988, 0.988, 0.973), fade), 1.0);
})";

GLuint compile(GLenum type, const char* src, std::string& error) {
  GLuint sh = glCreateShader(type);
  glShaderSource(sh, 1, &src, nullptr);
  glCompileShader(sh);
  GLint ok = 0;
  glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {0};
    glGetShaderInfoLog(sh, sizeof log - 1, nullptr, log);
    error = std::string("shader: ") + log;
    glDeleteShader(sh);
    return 0;
  }
  return sh;
}

class GlRenderer final : public FaceRenderer {
 public:
  bool init(std::string& error) {
    GLuint vs = compile(GL_VERTEX_SHADER, kVertex, error), fs = vs ? compile(GL_FRAGMENT_SHADER, kFragment, error) : 0;
    if (!vs || !fs) return false;
    program_ = glCreateProgram();
    glAttachShader(program_, vs);
    glAttachShader(program_, fs);
    glLinkProgram(program_);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(program_, GL_LINK_STATUS, &ok);
    if (!ok) return error = "shader program does not link", false;
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &vbo_);
    glGenBuffers(1, &tri_);
    glGenBuffers(1, &lines_);
    glGenBuffers(1, &points_);
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 7 * sizeof(float), (void*)0);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 7 * sizeof(float), (void*)(3 * sizeof(float)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, 7 * sizeof(float), (void*)(6 * sizeof(float)));
    glBindVertexArray(0);
    warm_up();
    return true;
  }

  // Software GL compiles a program variant for each state it is drawn in
  // (about 100 ms each under llvmpipe): every pass drawn once at start-up, on
  // a one-triangle mesh into a tiny target, moves that out of the frames.
  void warm_up() {
    // A grid of about the face's size (106 x 106 vertices), drawn at about a
    // pane's size: llvmpipe's first draw of that many vertices into a large
    // target costs as much as a new state.
    const int g = 106;
    Eigen::MatrixXd V(g * g, 3), N = Eigen::MatrixXd::Zero(g * g, 3);
    for (int i = 0; i < g * g; ++i) V.row(i) << (i % g) * 0.2 - 10.6, (i / g) * 0.2 - 8.6, 0;
    N.col(2).setOnes();
    Eigen::MatrixXi F(2 * (g - 1) * (g - 1), 3);
    for (int y = 0, f = 0; y + 1 < g; ++y)
      for (int x = 0; x + 1 < g; ++x) {
        const int a = y * g + x;
        F.row(f++) << a, a + 1, a + g;
        F.row(f++) << a + 1, a + g + 1, a + g;
      }
    set_mesh(V, N, F);
    std::vector<int> mid(static_cast<size_t>(g));
    for (int x = 0; x < g; ++x) mid[size_t(x)] = g * (g / 2) + x;
    set_lines({mid});
    set_points(mid);
    DrawOptions all;
    all.wireframe = all.colour_map = all.handles = true;
    draw(768, 768, Camera(), all);
    draw(800, 800, Camera(), DrawOptions());
    draw_canvas_view(768, 768, 90);
    glFinish();
    // Forget the dummy: the first real face sets the orbit centre and uploads its triangles.
    has_target_ = has_face_target_ = false;
    depth_shift_ = 0;
    tris_ = -1;
    last_ = Key{};
    canvas_.key = CanvasKey{};
  }

  ~GlRenderer() override {
    glDeleteProgram(program_);
    glDeleteVertexArrays(1, &vao_);
    GLuint b[] = {vbo_, tri_, lines_, points_};
    glDeleteBuffers(4, b);
    if (reference_) glDeleteTextures(1, &reference_);
    for (Target* t : {&view_, &canvas_.target}) {
      glDeleteFramebuffers(1, &t->fbo);
      glDeleteTextures(1, &t->tex);
      glDeleteRenderbuffers(1, &t->depth);
    }
  }

  void set_mesh(const Eigen::MatrixXd& V, const Eigen::MatrixXd& N, const Eigen::MatrixXi& F) override {
    n_ = int(V.rows());
    if (data_.size() != size_t(n_) * 7) data_.assign(size_t(n_) * 7, 0.f);
    for (int i = 0; i < n_; ++i)
      for (int k = 0; k < 3; ++k) {
        data_[size_t(i) * 7 + k] = float(V(i, k));
        data_[size_t(i) * 7 + 3 + k] = N.rows() == V.rows() ? float(N(i, k)) : 0.f;
      }
    if (!has_target_ && n_ > 0) {
      // The orbit centre until the curve handles come: the middle of the bounding box.
      const Eigen::RowVector3d c = (V.colwise().minCoeff() + V.colwise().maxCoeff()) / 2;
      target_ = glm::vec3(float(c.x()), float(c.y()), float(c.z()));
      head_mid_z_ = float(c.z());
      has_target_ = true;
    }
    upload_vertices();
    if (F.rows() != tris_) {
      std::vector<unsigned> idx(size_t(F.rows()) * 3);
      for (Eigen::Index f = 0; f < F.rows(); ++f)
        for (int k = 0; k < 3; ++k) idx[size_t(f) * 3 + k] = unsigned(F(f, k));
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, tri_);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(idx.size() * sizeof(unsigned)), idx.data(), GL_STATIC_DRAW);
      tris_ = int(F.rows());
    }
  }

  void set_scalars(const std::vector<float>& s) override {
    if (int(s.size()) != n_) return;
    for (int i = 0; i < n_; ++i) data_[size_t(i) * 7 + 6] = s[size_t(i)];
    upload_vertices();
  }

  void set_lines(const std::vector<std::vector<int>>& polylines) override {
    std::vector<unsigned> idx;
    if (!has_face_target_ && !polylines.empty() && n_ > 0) {
      // The face, not the head and neck, in the middle of the view: the handles' bounding box.
      glm::vec3 lo(1e9f), hi(-1e9f);
      for (const auto& p : polylines)
        for (int v : p)
          if (v >= 0 && v < n_) {
            const glm::vec3 q(data_[size_t(v) * 7], data_[size_t(v) * 7 + 1], data_[size_t(v) * 7 + 2]);
            lo = glm::min(lo, q), hi = glm::max(hi, q);
          }
      // Orbit about the head's middle depth, the camera as far again in front:
      // the front view is framed on the face as before, and a side view holds
      // the whole head from nose to back instead of swinging round the face.
      if (lo.x <= hi.x) {
        target_ = (lo + hi) * 0.5f, has_face_target_ = true;
        depth_shift_ = std::max(0.f, target_.z - head_mid_z_);
        target_.z -= depth_shift_;
      }
    }
    for (const auto& p : polylines)
      for (size_t k = 1; k < p.size(); ++k) idx.push_back(unsigned(p[k - 1])), idx.push_back(unsigned(p[k]));
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, lines_);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(idx.size() * sizeof(unsigned)), idx.data(), GL_STATIC_DRAW);
    n_lines_ = int(idx.size());
    ++revision_;
  }

  void set_points(const std::vector<int>& vertices) override {
    std::vector<unsigned> idx(vertices.begin(), vertices.end());
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, points_);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(idx.size() * sizeof(unsigned)), idx.data(), GL_STATIC_DRAW);
    n_points_ = int(idx.size());
    ++revision_;
  }

  uintptr_t set_reference(const uint8_t* rgb, int w, int h) override {
    if (reference_) glDeleteTextures(1, &reference_), reference_ = 0;
    if (!rgb || w <= 0 || h <= 0) return 0;
    glGenTextures(1, &reference_);
    glBindTexture(GL_TEXTURE_2D, reference_);
    GLint align = 4;
    glGetIntegerv(GL_UNPACK_ALIGNMENT, &align);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);  // rows of w * 3 bytes
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, w, h, 0, GL_RGB, GL_UNSIGNED_BYTE, rgb);
    glPixelStorei(GL_UNPACK_ALIGNMENT, align);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);  // scaled to the canvas
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    return reference_;
  }

  void (*opaque_callback())(const ImDrawList*, const ImDrawCmd*) override {
    return [](const ImDrawList*, const ImDrawCmd*) { glDisable(GL_BLEND); };
  }

  uintptr_t draw(int w, int h, const Camera& c, const DrawOptions& o) override {
    if (w <= 0 || h <= 0) return 0;
    // Nothing changed since the last frame: the image is still in the texture.
    const Key key{w, h, c.yaw, c.pitch, c.distance, c.pan_x, c.pan_y, o.wireframe, o.colour_map, o.handles, revision_};
    if (view_.fbo && key == last_) return uintptr_t(view_.tex);
    last_ = key;
    resize(view_, w, h);
    GLint old_fbo = 0, old_vp[4];
    glGetIntegerv(GL_FRAMEBUFFER_BINDING, &old_fbo);
    glGetIntegerv(GL_VIEWPORT, old_vp);
    glBindFramebuffer(GL_FRAMEBUFFER, view_.fbo);
    glViewport(0, 0, w, h);
    glClearColor(0.16f, 0.17f, 0.20f, 1.f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (n_ > 0 && tris_ > 0) {
      glEnable(GL_DEPTH_TEST);
      glDisable(GL_CULL_FACE);
      glDisable(GL_BLEND);
      glDisable(GL_SCISSOR_TEST);
      glm::mat4 view = glm::translate(glm::mat4(1.f), glm::vec3(-c.pan_x, -c.pan_y, -(c.distance + depth_shift_)));
      view = glm::rotate(view, glm::radians(c.pitch), glm::vec3(1, 0, 0));
      view = glm::rotate(view, glm::radians(c.yaw), glm::vec3(0, 1, 0));
      view = glm::translate(view, -target_);
      const glm::mat4 proj = glm::perspective(glm::radians(30.f), float(w) / float(h), 1.f, 1000.f);
      const glm::mat4 mvp = proj * view;
      glUseProgram(program_);
      glUniformMatrix4fv(glGetUniformLocation(program_, "mvp"), 1, GL_FALSE, glm::value_ptr(mvp));
      glUniformMatrix4fv(glGetUniformLocation(program_, "mv"), 1, GL_FALSE, glm::value_ptr(view));
      const GLint mode = glGetUniformLocation(program_, "mode"), flat = glGetUniformLocation(program_, "flat_colour");
      glUniform1i(glGetUniformLocation(program_, "colour_map"), o.colour_map ? 1 : 0);
      glUniform1f(glGetUniformLocation(program_, "fade"), 0.f);
      glBindVertexArray(vao_);
      // Surface pushed back a little so lines on it win the depth test.
      glEnable(GL_POLYGON_OFFSET_FILL);
      glPolygonOffset(1.f, 1.f);
      glUniform1i(mode, 0);
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, tri_);
      glDrawElements(GL_TRIANGLES, tris_ * 3, GL_UNSIGNED_INT, nullptr);
      glDisable(GL_POLYGON_OFFSET_FILL);
      glUniform1i(mode, 1);
      if (o.wireframe) {
        glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
        glUniform3f(flat, 0.25f, 0.25f, 0.30f);
        glDrawElements(GL_TRIANGLES, tris_ * 3, GL_UNSIGNED_INT, nullptr);
        glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
      }
      if (o.handles && n_lines_ > 0) {
        glUniform3f(flat, 0.10f, 0.45f, 0.95f);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, lines_);
        glDrawElements(GL_LINES, n_lines_, GL_UNSIGNED_INT, nullptr);
      }
      if (n_points_ > 0) {
        glPointSize(5.f);
        glUniform3f(flat, 0.95f, 0.15f, 0.10f);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, points_);
        glDrawElements(GL_POINTS, n_points_, GL_UNSIGNED_INT, nullptr);
      }
      glBindVertexArray(0);
      glUseProgram(0);
      glDisable(GL_DEPTH_TEST);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(old_fbo));
    glViewport(old_vp[0], old_vp[1], old_vp[2], old_vp[3]);
    return uintptr_t(view_.tex);
  }

  uintptr_t draw_canvas_view(int w, int h, double yaw) override {
    if (w <= 0 || h <= 0 || n_ <= 0 || tris_ <= 0) return 0;
    const CanvasKey key{w, h, yaw, revision_};
    if (canvas_.target.fbo && key == canvas_.key) return uintptr_t(canvas_.target.tex);
    canvas_.key = key;
    resize(canvas_.target, w, h);
    GLint old_fbo = 0, old_vp[4];
    glGetIntegerv(GL_FRAMEBUFFER_BINDING, &old_fbo);
    glGetIntegerv(GL_VIEWPORT, old_vp);
    glBindFramebuffer(GL_FRAMEBUFFER, canvas_.target.fbo);
    glViewport(0, 0, w, h);
    glClearColor(0.988f, 0.988f, 0.973f, 1.f);  // the paper
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glDisable(GL_SCISSOR_TEST);
    // ortho_view(yaw)'s rows (right, up, towards the viewer) as the eye frame;
    // canvas point 128 + 9 x is NDC 9 x / 128, and 128 - 9 (y - 2) is NDC 9 (y - 2) / 128
    // (the image's first row is the canvas's bottom); depth: 100 cm either way.
    const float a = float(yaw * M_PI / 180.0), c = std::cos(a), s = std::sin(a), k = 9.f / 128.f;
    glm::mat4 mv(1.f), mvp(0.f);  // column-major: m[column][row]
    mv[0][0] = c, mv[2][0] = s, mv[0][2] = -s, mv[2][2] = c;
    mvp[0][0] = k * c, mvp[2][0] = k * s;
    mvp[1][1] = k, mvp[3][1] = -2.f * k;
    mvp[0][2] = s / 100.f, mvp[2][2] = -c / 100.f;  // NDC z = -(towards the viewer) / 100
    mvp[3][3] = 1.f;
    glUseProgram(program_);
    glUniformMatrix4fv(glGetUniformLocation(program_, "mvp"), 1, GL_FALSE, glm::value_ptr(mvp));
    glUniformMatrix4fv(glGetUniformLocation(program_, "mv"), 1, GL_FALSE, glm::value_ptr(mv));
    glUniform1i(glGetUniformLocation(program_, "mode"), 0);
    glUniform1i(glGetUniformLocation(program_, "colour_map"), 0);
    glUniform1f(glGetUniformLocation(program_, "fade"), 0.55f);
    glBindVertexArray(vao_);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, tri_);
    glDrawElements(GL_TRIANGLES, tris_ * 3, GL_UNSIGNED_INT, nullptr);
    glBindVertexArray(0);
    glUseProgram(0);
    glDisable(GL_DEPTH_TEST);
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(old_fbo));
    glViewport(old_vp[0], old_vp[1], old_vp[2], old_vp[3]);
    return uintptr_t(canvas_.target.tex);
  }

 private:
  struct Key {
    int w, h;
    float yaw, pitch, distance, pan_x, pan_y;
    bool wireframe, colour_map, handles;
    long revision;
    bool operator==(const Key& k) const {
      return w == k.w && h == k.h && yaw == k.yaw && pitch == k.pitch && distance == k.distance && pan_x == k.pan_x &&
             pan_y == k.pan_y && wireframe == k.wireframe && colour_map == k.colour_map && handles == k.handles &&
             revision == k.revision;
    }
  };

  void upload_vertices() {
    ++revision_;
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data_.size() * sizeof(float)), data_.data(), GL_DYNAMIC_DRAW);
  }

  // An offscreen colour texture with a depth buffer.
  struct Target {
    GLuint fbo = 0, tex = 0, depth = 0;
    int w = 0, h = 0;
  };
  struct CanvasKey {
    int w = 0, h = 0;
    double yaw = 0;
    long revision = -1;
    bool operator==(const CanvasKey& k) const { return w == k.w && h == k.h && yaw == k.yaw && revision == k.revision; }
  };

  void resize(Target& t, int w, int h) {
    if (w == t.w && h == t.h && t.fbo) return;
    if (!t.fbo) glGenFramebuffers(1, &t.fbo), glGenTextures(1, &t.tex), glGenRenderbuffers(1, &t.depth);
    glBindTexture(GL_TEXTURE_2D, t.tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);  // shown 1:1
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glBindRenderbuffer(GL_RENDERBUFFER, t.depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    GLint old = 0;
    glGetIntegerv(GL_FRAMEBUFFER_BINDING, &old);
    glBindFramebuffer(GL_FRAMEBUFFER, t.fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.tex, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.depth);
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(old));
    t.w = w, t.h = h;
  }

  GLuint program_ = 0, vao_ = 0, vbo_ = 0, tri_ = 0, lines_ = 0, points_ = 0;
  GLuint reference_ = 0;  // the picture to trace (set_reference)
  Target view_;                                  // the 3D pane
  struct { Target target; CanvasKey key; } canvas_;  // the canvas's view in refinement
  int n_ = 0, tris_ = 0, n_lines_ = 0, n_points_ = 0;
  std::vector<float> data_;  // #V by 7: position, normal, scalar
  glm::vec3 target_{0, 0, 0};
  float head_mid_z_ = 0, depth_shift_ = 0;  // the orbit centre's depth behind the face's (cm)
  long revision_ = 0;  // bumps with every change of what is drawn
  Key last_{};
  bool has_target_ = false, has_face_target_ = false;
};

}  // namespace

std::unique_ptr<FaceRenderer> make_gl_renderer(std::string& error) {
  auto r = std::make_unique<GlRenderer>();
  if (!r->init(error)) return nullptr;
  return r;
}

}  // namespace s2f::desktop
