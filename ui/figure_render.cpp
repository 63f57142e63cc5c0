// Off-screen figure rendering: a framebuffer object as the target, a temporary ImGui context with
// the app's fonts and style, the ImGui OpenGL2 backend (the renderer the app itself uses), one
// glReadPixels. gl* is called directly; the executable's GL library provides it.
#include "ui/figure_render.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <backends/imgui_impl_opengl2.h>
#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>

#include "ui/imgui_setup.h"
#include "ui/ui_driver.h"

namespace hst::ui {

namespace {

constexpr float kPadding_px = 8.0f;   // around the panels
constexpr float kSpacing_px = 8.0f;   // between stacked panels
constexpr int kMaxSettleFrames = 4;   // frames until the draw data stops changing

bool HasFramebufferObjects() {
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  int major = 0;
  if (version && std::sscanf(version, "%d", &major) == 1 && major >= 3) return true;
  const char* extensions = reinterpret_cast<const char*>(glGetString(GL_EXTENSIONS));
  return extensions && std::strstr(extensions, "GL_ARB_framebuffer_object");
}

// the GL state this renderer changes and the ImGui backend does not put back itself
class SavedGlState {
 public:
  SavedGlState() {
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw_fbo_);
    glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read_fbo_);
    glGetIntegerv(GL_RENDERBUFFER_BINDING, &renderbuffer_);
    glGetIntegerv(GL_VIEWPORT, viewport_);
    glGetIntegerv(GL_SCISSOR_BOX, scissor_box_);
    scissor_test_ = glIsEnabled(GL_SCISSOR_TEST);
    glGetFloatv(GL_COLOR_CLEAR_VALUE, clear_color_);
    glGetIntegerv(GL_PACK_ALIGNMENT, &pack_alignment_);
  }
  ~SavedGlState() {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(draw_fbo_));
    glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(read_fbo_));
    glBindRenderbuffer(GL_RENDERBUFFER, static_cast<GLuint>(renderbuffer_));
    glViewport(viewport_[0], viewport_[1], viewport_[2], viewport_[3]);
    glScissor(scissor_box_[0], scissor_box_[1], scissor_box_[2], scissor_box_[3]);
    if (scissor_test_) glEnable(GL_SCISSOR_TEST);
    else glDisable(GL_SCISSOR_TEST);
    glClearColor(clear_color_[0], clear_color_[1], clear_color_[2], clear_color_[3]);
    glPixelStorei(GL_PACK_ALIGNMENT, pack_alignment_);
  }
  SavedGlState(const SavedGlState&) = delete;
  SavedGlState& operator=(const SavedGlState&) = delete;

 private:
  GLint draw_fbo_ = 0, read_fbo_ = 0, renderbuffer_ = 0;
  GLint viewport_[4] = {0, 0, 0, 0};
  GLint scissor_box_[4] = {0, 0, 0, 0};
  GLboolean scissor_test_ = GL_FALSE;
  GLfloat clear_color_[4] = {0, 0, 0, 0};
  GLint pack_alignment_ = 4;
};

// an RGBA8 colour renderbuffer in a framebuffer object, bound for drawing and reading while alive
class OffscreenTarget {
 public:
  OffscreenTarget(int width, int height) {
    glGenRenderbuffers(1, &color_);
    glBindRenderbuffer(GL_RENDERBUFFER, color_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glGenFramebuffers(1, &fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  }
  ~OffscreenTarget() {
    glDeleteFramebuffers(1, &fbo_);
    glDeleteRenderbuffers(1, &color_);
  }
  OffscreenTarget(const OffscreenTarget&) = delete;
  OffscreenTarget& operator=(const OffscreenTarget&) = delete;

  bool complete() const { return glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE; }

 private:
  GLuint color_ = 0, fbo_ = 0;
};

// an ImGui context of our own with the OpenGL2 renderer attached; the caller's context (if any)
// is current again once this is gone
class TemporaryImGui {
 public:
  TemporaryImGui(int width, int height) : previous_(ImGui::GetCurrentContext()) {
    context_ = CreateUiContext(UiOptions{}, nullptr);
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
    io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
    io.DeltaTime = 1.0f / 60.0f;
    backend_ = ImGui_ImplOpenGL2_Init();
  }
  ~TemporaryImGui() {
    // the font texture goes while this context's backend data is current
    if (backend_) ImGui_ImplOpenGL2_Shutdown();
    DestroyUiContext(context_);
    ImGui::SetCurrentContext(previous_);
  }
  TemporaryImGui(const TemporaryImGui&) = delete;
  TemporaryImGui& operator=(const TemporaryImGui&) = delete;

  bool backend_ready() const { return backend_; }

 private:
  ImGuiContext* previous_ = nullptr;
  ImGuiContext* context_ = nullptr;
  bool backend_ = false;
};

// one ImGui frame holding the panels in a full-size window
void BuildFrame(const std::vector<FigureSpec>& panels, int height) {
  ImGui_ImplOpenGL2_NewFrame();
  ImGui::NewFrame();
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImGui::GetIO().DisplaySize);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(kPadding_px, kPadding_px));
  ImGui::PushStyleVar(ImGuiStyleVar_ItemSpacing, ImVec2(kSpacing_px, kSpacing_px));
  ImGui::Begin("##figure", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoScrollWithMouse);
  const int n = static_cast<int>(panels.size());
  const float share = std::floor((static_cast<float>(height) - 2 * kPadding_px - (n - 1) * kSpacing_px) / n);
  for (int i = 0; i < n; ++i) {
    ImGui::PushID(i);
    // the last panel takes what rounding left over
    DrawFigure(panels[static_cast<std::size_t>(i)], ImVec2(0, i + 1 < n ? share : 0));
    ImGui::PopID();
  }
  ImGui::End();
  ImGui::PopStyleVar(2);
  ImGui::Render();
}

void CheckRequest(const std::vector<FigureSpec>& panels, int width, int height) {
  if (panels.empty()) throw FigureRenderError("no figure to render");
  for (const FigureSpec& f : panels)
    if (!IsWellFormed(f)) throw FigureRenderError("figure \"" + f.title + "\": a series has columns of unequal length");
  const int min_height = static_cast<int>(panels.size()) * 48 + 2 * static_cast<int>(kPadding_px);
  if (width < 64 || height < min_height)
    throw FigureRenderError("a figure of " + std::to_string(width) + " x " + std::to_string(height) +
                            " pixels is too small to draw (at least 64 x " + std::to_string(min_height) + ")");
  if (!glGetString(GL_VERSION)) throw FigureRenderError("no current OpenGL context to render the figure with");
  if (!HasFramebufferObjects())
    throw FigureRenderError(std::string("rendering a figure needs framebuffer objects (OpenGL 3.0); this context is ") +
                            reinterpret_cast<const char*>(glGetString(GL_VERSION)));
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (width > max_size || height > max_size)
    throw FigureRenderError("a figure of " + std::to_string(width) + " x " + std::to_string(height) +
                            " pixels exceeds this OpenGL context's limit of " + std::to_string(max_size));
}

}  // namespace

Image RenderFigurePanels(const std::vector<FigureSpec>& panels, int width, int height) {
  CheckRequest(panels, width, height);
  // errors left by others are not ours to report (bounded: a lost context repeats its error)
  for (int i = 0; i < 32 && glGetError() != GL_NO_ERROR; ++i) {
  }
  const SavedGlState saved;
  const OffscreenTarget target(width, height);
  if (!target.complete()) throw FigureRenderError("the figure's off-screen framebuffer is incomplete");
  const TemporaryImGui imgui(width, height);
  if (!imgui.backend_ready()) throw FigureRenderError("the ImGui OpenGL2 backend did not start for the figure");

  // the plot widget lays out in one frame, but build until the picture settles all the same
  BuildFrame(panels, height);
  std::uint64_t last = DrawDataHash();
  for (int frame = 1; frame < kMaxSettleFrames; ++frame) {
    BuildFrame(panels, height);
    const std::uint64_t h = DrawDataHash();
    if (h == last) break;
    last = h;
  }

  glViewport(0, 0, width, height);
  glDisable(GL_SCISSOR_TEST);
  const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
  glClearColor(bg.x, bg.y, bg.z, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL2_RenderDrawData(ImGui::GetDrawData());

  Image image;
  image.width = width;
  image.height = height;
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  std::vector<std::uint8_t> bottom_up(row * static_cast<std::size_t>(height));
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  if (const GLenum error = glGetError(); error != GL_NO_ERROR)
    throw FigureRenderError("OpenGL error " + std::to_string(error) + " while rendering the figure");
  image.rgba.resize(bottom_up.size());
  for (int y = 0; y < height; ++y)
    std::memcpy(image.rgba.data() + static_cast<std::size_t>(y) * row,
                bottom_up.data() + static_cast<std::size_t>(height - 1 - y) * row, row);
  // opaque: ImGui's blending leaves partial alpha behind, which viewers would show as holes
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
  return image;
}

Image RenderFigure(const FigureSpec& figure, int width, int height) {
  return RenderFigurePanels(std::vector<FigureSpec>{figure}, width, height);
}

}  // namespace hst::ui
