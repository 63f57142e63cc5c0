// The OpenGL scene renderer: GLSL 1.20 on a compatibility context, identical on OSMesa llvmpipe
// and GLX llvmpipe. Each view renders at 2x2 supersampling into an FBO (colour + depth
// renderbuffers) and is resolved by a linear blit (an exact 2x2 box filter) into the texture the
// panel shows. gl* is called directly; the executable's GL library provides it.
//
// Index of this file:
// [SECTION] shaders
// [SECTION] render targets
// [SECTION] drawing
// [SECTION] the renderer

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <vector>

#include "ui/scene_mesh.h"
#include "ui/scene_renderer.h"

namespace hst::ui {

namespace {

constexpr int kSupersample = 2;

//---------------- [SECTION] shaders ----------------

// lit surfaces get a key light from the viewer's upper right plus ambient and a little specular;
// lines are unlit (u_lit = 0). Two-sided: back faces are shaded with the flipped normal.
constexpr const char* kVertexShader = R"(#version 120
attribute vec3 a_position;
attribute vec3 a_normal;
uniform mat4 u_mvp;
uniform mat3 u_normal_to_eye;
varying vec3 v_normal_eye;
void main() {
  v_normal_eye = u_normal_to_eye * a_normal;
  gl_Position = u_mvp * vec4(a_position, 1.0);
}
)";

constexpr const char* kFragmentShader = R"(#version 120
uniform vec4 u_color;
uniform float u_lit;
varying vec3 v_normal_eye;
void main() {
  vec3 n = normalize(v_normal_eye);
  if (!gl_FrontFacing) n = -n;
  vec3 l = normalize(vec3(0.35, 0.55, 1.0));
  float diffuse = max(dot(n, l), 0.0);
  vec3 h = normalize(l + vec3(0.0, 0.0, 1.0));
  float specular = pow(max(dot(n, h), 0.0), 32.0);
  vec3 lit = u_color.rgb * (0.32 + 0.68 * diffuse) + vec3(0.18 * specular);
  gl_FragColor = vec4(mix(u_color.rgb, lit, u_lit), u_color.a);
}
)";

bool Compile(GLuint shader, const char* source, std::string* error) {
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok) return true;
  char log[1024] = {};
  glGetShaderInfoLog(shader, sizeof log, nullptr, log);
  *error = std::string("scene shader does not compile: ") + log;
  return false;
}

//---------------- [SECTION] render targets ----------------

// one view's off-screen targets: a supersampled one to draw in and a texture to show
struct Target {
  GLuint draw_fbo = 0, color_rb = 0, depth_rb = 0;
  GLuint resolve_fbo = 0, texture = 0;
  int width = 0, height = 0;  // of the texture
  bool used = false;          // drawn in the current frame

  void Release() {
    if (draw_fbo) glDeleteFramebuffers(1, &draw_fbo);
    if (resolve_fbo) glDeleteFramebuffers(1, &resolve_fbo);
    if (color_rb) glDeleteRenderbuffers(1, &color_rb);
    if (depth_rb) glDeleteRenderbuffers(1, &depth_rb);
    if (texture) glDeleteTextures(1, &texture);
    *this = Target{};
  }

  bool Create(int w, int h) {
    Release();
    width = w;
    height = h;
    const int sw = w * kSupersample, sh = h * kSupersample;
    glGenRenderbuffers(1, &color_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, color_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, sw, sh);
    glGenRenderbuffers(1, &depth_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, sw, sh);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    glGenFramebuffers(1, &draw_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
    const bool draw_ok = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;

    glGenTextures(1, &texture);
    glBindTexture(GL_TEXTURE_2D, texture);
    // shown 1:1, so nearest: no extra blur on top of the resolve
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glBindTexture(GL_TEXTURE_2D, 0);
    glGenFramebuffers(1, &resolve_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture, 0);
    const bool resolve_ok = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
    return draw_ok && resolve_ok;
  }
};

//---------------- [SECTION] drawing ----------------

struct Translucent {
  float depth;  // distance of its centre from the eye
  Mesh mesh;
  Rgba color;
};

Eigen::Vector3f Centroid(const Mesh& m) {
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  for (const Eigen::Vector3f& p : m.positions) c += p;
  return m.positions.empty() ? c : Eigen::Vector3f(c / static_cast<float>(m.positions.size()));
}

//---------------- [SECTION] the renderer ----------------

class GlSceneRenderer final : public SceneRenderer {
 public:
  bool Init(std::string* error) {
    const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    if (!version) {
      *error = "no current OpenGL context for the 3-D view";
      return false;
    }
    int major = 0;
    if (std::sscanf(version, "%d", &major) != 1 || major < 3) {
      *error = std::string("the 3-D view needs OpenGL 3.0 (framebuffer objects); this context is ") + version;
      return false;
    }
    info_ = std::string(reinterpret_cast<const char*>(glGetString(GL_RENDERER))) + " | " + version;
    const GLuint vs = glCreateShader(GL_VERTEX_SHADER), fs = glCreateShader(GL_FRAGMENT_SHADER);
    const bool compiled = Compile(vs, kVertexShader, error) && Compile(fs, kFragmentShader, error);
    if (compiled) {
      program_ = glCreateProgram();
      glAttachShader(program_, vs);
      glAttachShader(program_, fs);
      glBindAttribLocation(program_, 0, "a_position");
      glBindAttribLocation(program_, 1, "a_normal");
      glLinkProgram(program_);
    }
    glDeleteShader(vs);
    glDeleteShader(fs);
    if (!compiled) return false;
    GLint linked = 0;
    glGetProgramiv(program_, GL_LINK_STATUS, &linked);
    if (!linked) {
      char log[1024] = {};
      glGetProgramInfoLog(program_, sizeof log, nullptr, log);
      *error = std::string("scene shader does not link: ") + log;
      return false;
    }
    u_mvp_ = glGetUniformLocation(program_, "u_mvp");
    u_normal_ = glGetUniformLocation(program_, "u_normal_to_eye");
    u_color_ = glGetUniformLocation(program_, "u_color");
    u_lit_ = glGetUniformLocation(program_, "u_lit");
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &vbo_);
    glGenBuffers(1, &ibo_);
    if (glGetError() != GL_NO_ERROR) {
      *error = "OpenGL error while creating the 3-D view";
      return false;
    }
    return true;
  }

  ~GlSceneRenderer() override {
    for (auto& [id, t] : targets_) t.Release();
    if (vbo_) glDeleteBuffers(1, &vbo_);
    if (ibo_) glDeleteBuffers(1, &ibo_);
    if (vao_) glDeleteVertexArrays(1, &vao_);
    if (program_) glDeleteProgram(program_);
  }

  void BeginFrame() override {
    for (auto& [id, t] : targets_) t.used = false;
  }

  void EndFrame() override {
    // views that were not drawn this frame (another screen is showing) give their memory back
    for (auto it = targets_.begin(); it != targets_.end();) {
      if (!it->second.used) {
        it->second.Release();
        it = targets_.erase(it);
      } else {
        ++it;
      }
    }
  }

  std::string RendererInfo() const override { return info_; }

  ImTextureID Render(ImGuiID view, const SceneDescription& scene, const OrbitCamera& camera, int width,
                     int height) override {
    if (width <= 0 || height <= 0) return nullptr;
    SaveState();
    Target& t = targets_[view];
    if (t.width != width || t.height != height || !t.texture) {
      if (!t.Create(width, height)) {
        RestoreState();
        return nullptr;
      }
    }
    t.used = true;
    glBindFramebuffer(GL_FRAMEBUFFER, t.draw_fbo);
    glViewport(0, 0, width * kSupersample, height * kSupersample);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(scene.background.r, scene.background.g, scene.background.b, 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glUseProgram(program_);
    glBindVertexArray(vao_);

    view_ = ViewMatrix(camera);
    const Eigen::Matrix4f mvp = ProjectionMatrix(camera, static_cast<float>(width) / height) * view_;
    glUniformMatrix4fv(u_mvp_, 1, GL_FALSE, mvp.data());  // Eigen is column-major, like GL
    const Eigen::Matrix3f normal_to_eye = view_.block<3, 3>(0, 0);
    glUniformMatrix3fv(u_normal_, 1, GL_FALSE, normal_to_eye.data());
    DrawScene(scene, camera);

    // resolve: 2x2 supersampled -> shown texture
    glBindFramebuffer(GL_READ_FRAMEBUFFER, t.draw_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, t.resolve_fbo);
    glBlitFramebuffer(0, 0, width * kSupersample, height * kSupersample, 0, 0, width, height, GL_COLOR_BUFFER_BIT,
                      GL_LINEAR);
    RestoreState();
    return reinterpret_cast<ImTextureID>(static_cast<intptr_t>(t.texture));
  }

 private:
  void DrawScene(const SceneDescription& scene, const OrbitCamera& camera) {
    // opaque lines: the workspace box, the axes, the paths, the tube means
    for (const SceneBox& b : scene.boxes) DrawLines(BoxEdges(b.min_D_m, b.max_D_m), GL_LINES, b.color, 1.0f);
    if (scene.show_axes) DrawAxes(scene);
    for (const ScenePolyline& l : scene.polylines) {
      std::vector<Eigen::Vector3f> pts;
      pts.reserve(l.points_D_m.size());
      for (const Eigen::Vector3d& p : l.points_D_m) pts.push_back(p.cast<float>());
      DrawLines(pts, GL_LINE_STRIP, l.color, l.width_px);
    }
    for (const SceneTube& tube : scene.tubes) {
      std::vector<Eigen::Vector3f> pts;
      for (const Eigen::Vector3d& p : tube.mean_D_m) pts.push_back(p.cast<float>());
      DrawLines(pts, GL_LINE_STRIP, tube.mean_color, 2.5f);
    }
    // opaque surfaces; translucent ones are collected and drawn back to front afterwards
    std::vector<Translucent> translucent;
    const Eigen::Vector3f eye = EyePosition(camera);
    const auto surface = [&](Mesh mesh, Rgba color) {
      if (color.a >= 0.999f) {
        DrawMesh(mesh, color);
      } else {
        const float depth = (Centroid(mesh) - eye).norm();
        translucent.push_back({depth, std::move(mesh), color});
      }
    };
    for (const SceneSphere& s : scene.spheres) surface(SphereMesh(s.center_D_m, s.radius_m), s.color);
    for (const SceneArrow& a : scene.arrows) {
      const double length = a.vector_D_m.norm();
      surface(ArrowMesh(a.origin_D_m, a.origin_D_m + a.vector_D_m, std::clamp(length * 0.04, 0.0004, 0.0015)), a.color);
    }
    for (const SceneEllipsoid& e : scene.ellipsoids) surface(EllipsoidMesh(e.mean_D_m, e.covariance_m2, e.k_sigma), e.color);
    for (const SceneTube& tube : scene.tubes) surface(TubeMesh(tube.mean_D_m, tube.covariance_m2, tube.k_sigma), tube.color);

    // stable sort: equal depths keep scene order, so frames are reproducible
    std::stable_sort(translucent.begin(), translucent.end(),
                     [](const Translucent& a, const Translucent& b) { return a.depth > b.depth; });
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    for (const Translucent& t : translucent) DrawMesh(t.mesh, t.color);
    glDisable(GL_CULL_FACE);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }

  void DrawAxes(const SceneDescription& scene) {
    Eigen::Vector3d lo, hi;
    SceneBounds(scene, &lo, &hi);
    const float len = static_cast<float>(0.15 * (hi - lo).maxCoeff());
    const Eigen::Vector3f o = Eigen::Vector3f::Zero();
    // x toward the user: vermillion; y right: bluish green; z up: sky blue (Okabe-Ito)
    DrawLines({o, Eigen::Vector3f(len, 0, 0)}, GL_LINES, {0.84f, 0.37f, 0.0f, 1}, 2.0f);
    DrawLines({o, Eigen::Vector3f(0, len, 0)}, GL_LINES, {0.0f, 0.62f, 0.45f, 1}, 2.0f);
    DrawLines({o, Eigen::Vector3f(0, 0, len)}, GL_LINES, {0.34f, 0.71f, 0.91f, 1}, 2.0f);
  }

  void DrawLines(const std::vector<Eigen::Vector3f>& pts, GLenum mode, Rgba color, float width_px) {
    if (pts.size() < 2) return;
    glUniform4f(u_color_, color.r, color.g, color.b, color.a);
    glUniform1f(u_lit_, 0.0f);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(pts.size() * sizeof(Eigen::Vector3f)), pts.data(),
                 GL_STREAM_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Eigen::Vector3f), nullptr);
    glDisableVertexAttribArray(1);
    glVertexAttrib3f(1, 0.0f, 0.0f, 1.0f);
    glLineWidth(std::max(1.0f, width_px * kSupersample));
    glDrawArrays(mode, 0, static_cast<GLsizei>(pts.size()));
    glLineWidth(1.0f);
  }

  void DrawMesh(const Mesh& m, Rgba color) {
    if (m.indices.empty()) return;
    interleaved_.resize(m.positions.size() * 6);
    for (size_t i = 0; i < m.positions.size(); ++i) {
      std::memcpy(&interleaved_[6 * i], m.positions[i].data(), 3 * sizeof(float));
      std::memcpy(&interleaved_[6 * i + 3], m.normals[i].data(), 3 * sizeof(float));
    }
    glUniform4f(u_color_, color.r, color.g, color.b, color.a);
    glUniform1f(u_lit_, 1.0f);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved_.size() * sizeof(float)), interleaved_.data(),
                 GL_STREAM_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.indices.size() * sizeof(std::uint32_t)),
                 m.indices.data(), GL_STREAM_DRAW);
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(m.indices.size()), GL_UNSIGNED_INT, nullptr);
  }

  void SaveState() {
    glGetIntegerv(GL_VIEWPORT, saved_viewport_);
    glGetIntegerv(GL_FRAMEBUFFER_BINDING, &saved_fbo_);
    saved_scissor_ = glIsEnabled(GL_SCISSOR_TEST);
  }

  // what the ImGui OpenGL2 backend cannot reset itself: it draws with client-side arrays and the
  // fixed-function pipeline, so no program, VAO or buffer may stay bound
  void RestoreState() {
    glUseProgram(0);
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(saved_fbo_));
    glViewport(saved_viewport_[0], saved_viewport_[1], saved_viewport_[2], saved_viewport_[3]);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
    glLineWidth(1.0f);
    if (saved_scissor_) glEnable(GL_SCISSOR_TEST);
    else glDisable(GL_SCISSOR_TEST);
  }

  std::string info_;
  GLuint program_ = 0, vao_ = 0, vbo_ = 0, ibo_ = 0;
  GLint u_mvp_ = -1, u_normal_ = -1, u_color_ = -1, u_lit_ = -1;
  Eigen::Matrix4f view_ = Eigen::Matrix4f::Identity();
  std::map<ImGuiID, Target> targets_;
  std::vector<float> interleaved_;
  GLint saved_viewport_[4] = {0, 0, 0, 0};
  GLint saved_fbo_ = 0;
  GLboolean saved_scissor_ = GL_FALSE;
};

}  // namespace

std::unique_ptr<SceneRenderer> CreateGlSceneRenderer(std::string* error) {
  auto renderer = std::make_unique<GlSceneRenderer>();
  if (!renderer->Init(error)) return nullptr;
  return renderer;
}

}  // namespace hst::ui
