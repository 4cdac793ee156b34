// The GL 3.3 core face renderer: one vertex buffer (position, normal, colour
// map scalar), the triangles, the curve handles as lines and the marked
// handles as points, drawn into an offscreen texture that the window shows
// as an image in the 3D pane. Core functions come straight from the GL
// library (libOpenGL exports them), so no extension loader is needed.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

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
  colour = vec4(base * (0.22 + 0.78 * d), 1.0);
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
    Eigen::MatrixXd V(3, 3), N = Eigen::MatrixXd::Zero(3, 3);
    V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
    N.col(2).setOnes();
    Eigen::MatrixXi F(1, 3);
    F << 0, 1, 2;
    set_mesh(V, N, F);
    set_lines({{0, 1, 2}});
    set_points({0});
    DrawOptions all;
    all.wireframe = all.colour_map = all.handles = true;
    draw(8, 8, Camera(), all);
    draw(8, 8, Camera(), DrawOptions());
    glFinish();
    // Forget the dummy: the first real face sets the orbit centre and uploads its triangles.
    has_target_ = has_face_target_ = false;
    tris_ = -1;
    last_ = Key{};
  }

  ~GlRenderer() override {
    glDeleteProgram(program_);
    glDeleteVertexArrays(1, &vao_);
    GLuint b[] = {vbo_, tri_, lines_, points_};
    glDeleteBuffers(4, b);
    glDeleteFramebuffers(1, &fbo_);
    glDeleteTextures(1, &tex_);
    glDeleteRenderbuffers(1, &depth_);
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
      if (lo.x <= hi.x) target_ = (lo + hi) * 0.5f, has_face_target_ = true;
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

  void (*opaque_callback())(const ImDrawList*, const ImDrawCmd*) override {
    return [](const ImDrawList*, const ImDrawCmd*) { glDisable(GL_BLEND); };
  }

  uintptr_t draw(int w, int h, const Camera& c, const DrawOptions& o) override {
    if (w <= 0 || h <= 0) return 0;
    // Nothing changed since the last frame: the image is still in the texture.
    const Key key{w, h, c.yaw, c.pitch, c.distance, c.pan_x, c.pan_y, o.wireframe, o.colour_map, o.handles, revision_};
    if (fbo_ && key == last_) return uintptr_t(tex_);
    last_ = key;
    resize(w, h);
    GLint old_fbo = 0, old_vp[4];
    glGetIntegerv(GL_FRAMEBUFFER_BINDING, &old_fbo);
    glGetIntegerv(GL_VIEWPORT, old_vp);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glViewport(0, 0, w, h);
    glClearColor(0.16f, 0.17f, 0.20f, 1.f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (n_ > 0 && tris_ > 0) {
      glEnable(GL_DEPTH_TEST);
      glDisable(GL_CULL_FACE);
      glDisable(GL_BLEND);
      glDisable(GL_SCISSOR_TEST);
      glm::mat4 view = glm::translate(glm::mat4(1.f), glm::vec3(-c.pan_x, -c.pan_y, -c.distance));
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
    return uintptr_t(tex_);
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

  void resize(int w, int h) {
    if (w == w_ && h == h_ && fbo_) return;
    if (!fbo_) glGenFramebuffers(1, &fbo_), glGenTextures(1, &tex_), glGenRenderbuffers(1, &depth_);
    glBindTexture(GL_TEXTURE_2D, tex_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);  // shown 1:1
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    GLint old = 0;
    glGetIntegerv(GL_FRAMEBUFFER_BINDING, &old);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, tex_, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(old));
    w_ = w, h_ = h;
  }

  GLuint program_ = 0, vao_ = 0, vbo_ = 0, tri_ = 0, lines_ = 0, points_ = 0;
  GLuint fbo_ = 0, tex_ = 0, depth_ = 0;
  int w_ = 0, h_ = 0, n_ = 0, tris_ = 0, n_lines_ = 0, n_points_ = 0;
  std::vector<float> data_;  // #V by 7: position, normal, scalar
  glm::vec3 target_{0, 0, 0};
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
