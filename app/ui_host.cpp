#include "app/ui_host.h"

#include <backends/imgui_impl_opengl2.h>
#include <imgui.h>

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "ui/image_io.h"
#include "app/spin_service.h"
#include "ui/scene_renderer.h"
#include "ui/ui_driver.h"

namespace hst::app {

UiHost::UiHost() = default;

UiHost::~UiHost() {
  // GL objects go while the context is still current, ImGui after its backends
  driver_.reset();
  app_.reset();
  spin_service_.reset();
  scene_renderer_.reset();
  if (gl2_backend_) ImGui_ImplOpenGL2_Shutdown();
  if (context_) {
    platform_.ShutdownImGui();
    ui::DestroyUiContext(context_);
  }
}

bool UiHost::Open(const HostOptions& options, std::string* error) {
  if (!platform_.Open(options.platform, error)) return false;
  ui::UiOptions ui_options;
  ui_options.content_scale = options.scale > 0 ? options.scale : platform_.ContentScale();
  context_ = ui::CreateUiContext(ui_options, &fonts_);
  platform_.InitImGui();
  if (!ImGui_ImplOpenGL2_Init()) {
    *error = "the ImGui OpenGL2 backend did not start";
    return false;
  }
  gl2_backend_ = true;
  std::string scene_error;
  scene_renderer_ = ui::CreateGlSceneRenderer(&scene_error);
  app_ = std::make_unique<ui::App>(options.initial);
  // without the 3-D renderer the rest of the UI still works; say why the views are empty
  if (!scene_renderer_) {
    std::fprintf(stderr, "skilltrainer: 3-D views disabled: %s\n", scene_error.c_str());
    app_->host_state().status = {"3-D views disabled: " + scene_error, ui::Severity::kWarning, 0.0};
  }
  app_->set_scene_renderer(scene_renderer_.get());
  spin_service_ = std::make_unique<SimulatedSpinService>();
  app_->set_spin_service(spin_service_.get());
  if (fonts_.fallback) app_->host_state().status = {fonts_.notice, ui::Severity::kWarning, 0.0};
  return true;
}

void UiHost::Frame(const ui::FrameInput* scripted, double dt_s, Image* capture) {
  const auto start = std::chrono::steady_clock::now();
  if (!platform_.PollEvents()) app_->host_state().quit_requested = true;
  ImGui_ImplOpenGL2_NewFrame();
  platform_.NewImGuiFrame();
  // after the backend, so scripted input wins over the window's
  if (scripted) ui::ApplyInput(ImGui::GetIO(), *scripted);
  app_->Frame(dt_s);

  int w = 0, h = 0;
  platform_.FramebufferSize(&w, &h);
  glViewport(0, 0, w, h);
  glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL2_RenderDrawData(ImGui::GetDrawData());
  if (capture) *capture = platform_.ReadPixels();
  platform_.Present();
  // the status bar shows the mean over each second of app time: readable, and constant while a
  // picture settles (it is still machine-dependent, so screenshot comparisons mask it)
  timing_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  ++timing_frames_;
  ui::AppState& state = app_->host_state();
  if (state.time_s - timing_since_s_ >= 1.0) {
    state.frame_ms = static_cast<float>(timing_ms_ / timing_frames_);
    timing_ms_ = 0.0;
    timing_frames_ = 0;
    timing_since_s_ = state.time_s;
  }
}

bool UiHost::Running() { return !app_->state().quit_requested; }

int UiHost::Settle(int max_frames, double dt_s) {
  const ui::FrameInput away;
  Frame(&away, dt_s);
  std::uint64_t last = ui::DrawDataHash();
  int run = 1;
  while (run < max_frames) {
    Frame(&away, dt_s);
    ++run;
    const std::uint64_t h = ui::DrawDataHash();
    if (h == last) break;
    last = h;
  }
  return run;
}

Image UiHost::Screenshot(const ui::FrameInput& input, double dt_s) {
  Image image;
  Frame(&input, dt_s, &image);
  return image;
}

ui::Driver& UiHost::driver() {
  if (!driver_) {
    driver_ = std::make_unique<ui::Driver>(*app_, [this](const ui::FrameInput& input, double dt_s) {
      Frame(&input, dt_s);
      held_ = input;
      held_.wheel = 0.0f;
      held_.text.clear();
    });
  }
  return *driver_;
}

Image UiHost::DriverScreenshot() { return Screenshot(held_, driver().dt_s()); }

ui::ScriptReport UiHost::RunScript(const ui::Script& script, const std::string& out_dir) {
  return ui::RunScript(script, driver(), [&](const std::string& name) {
    const std::string path = (std::filesystem::path(out_dir) / (name + ".png")).string();
    std::string error;
    if (!ui::WritePng(path, DriverScreenshot(), &error)) throw std::runtime_error(error);
    return path;
  });
}

std::string UiHost::GlRenderer() const {
  const GLubyte* s = glGetString(GL_RENDERER);
  return s ? reinterpret_cast<const char*>(s) : "";
}

std::string UiHost::GlVersion() const {
  const GLubyte* s = glGetString(GL_VERSION);
  return s ? reinterpret_cast<const char*>(s) : "";
}

std::string DefaultWorkspaceDir() {
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg) return std::string(xdg) + "/skilltrainer";
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.local/share/skilltrainer";
  return "skilltrainer-workspace";
}

bool ParseSize(const std::string& text, int* width, int* height) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X')) return false;
  if (w < 64 || h < 64 || w > 8192 || h > 8192) return false;
  *width = w;
  *height = h;
  return true;
}

}  // namespace hst::app
