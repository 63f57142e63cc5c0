// Everything a running UI needs on top of a Platform: the ImGui context and fonts, the OpenGL2
// renderer backend, the GL scene renderer and the App, plus the per-frame sequence both
// executables share (headless.md 5.2):
//
//   platform events -> GL2 backend NewFrame -> platform NewFrame -> scripted input -> App::Frame
//   (NewFrame, panels, the scene's FBO passes, Render, intents) -> clear, draw ImGui -> read back
//   (screenshots) -> present
//
// Compiled into both executables; the Platform implementation decides window or off-screen.
#pragma once

#include <memory>
#include <string>

#include "app/platform.h"
#include "ui/app.h"
#include "ui/imgui_setup.h"
#include "ui/input.h"
#include "ui/ui_script.h"

struct ImGuiContext;

namespace hst::ui {
class Driver;
class SceneRenderer;
class SpinService;
}  // namespace hst::ui

namespace hst::app {

// clang-format off
struct HostOptions {
  PlatformOptions platform;
  float scale = 0.0f;                        // UI scale; 0 = the monitor's content scale
  ui::AppState initial;                      // the state the app starts in
};
// clang-format on

class UiHost {
 public:
  UiHost();
  ~UiHost();
  UiHost(const UiHost&) = delete;
  UiHost& operator=(const UiHost&) = delete;

  bool Open(const HostOptions& options, std::string* error);

  // one frame of dt_s seconds; scripted input replaces the platform's when given; with capture,
  // the rendered frame is read back before it is presented
  void Frame(const ui::FrameInput* scripted, double dt_s, Image* capture = nullptr);
  // false once the window was closed or the app asked to quit
  bool Running();

  // run frames with no input (pointer away) until the picture is stable (at most max_frames)
  int Settle(int max_frames = 10, double dt_s = 1.0 / 60.0);
  // one more frame with the given input, captured
  Image Screenshot(const ui::FrameInput& input = {}, double dt_s = 1.0 / 60.0);

  // the driver over this host (created on first use; from then on the widget registry is
  // installed): clicks, keys, typing by automation name
  ui::Driver& driver();
  // one more frame with the driver's current input (pointer, held buttons), captured
  Image DriverScreenshot();
  // drive the UI with a script; screenshots go to out_dir/<name>.png
  ui::ScriptReport RunScript(const ui::Script& script, const std::string& out_dir);

  ui::App& app() { return *app_; }
  Platform& platform() { return platform_; }
  const ui::FontReport& fonts() const { return fonts_; }
  // GL_RENDERER and GL_VERSION of the context
  std::string GlRenderer() const;
  std::string GlVersion() const;

 private:
  Platform platform_;
  ImGuiContext* context_ = nullptr;
  bool gl2_backend_ = false;
  ui::FontReport fonts_;
  std::unique_ptr<ui::SceneRenderer> scene_renderer_;
  std::unique_ptr<ui::SpinService> spin_service_;  // the hand-spinning simulation (app/spin_service.h)
  std::unique_ptr<ui::App> app_;
  std::unique_ptr<ui::Driver> driver_;
  ui::FrameInput held_;      // the driver's latest input minus one-shot parts (wheel, text)
  double timing_ms_ = 0.0;   // wall time of the frames since the last frame_ms update
  int timing_frames_ = 0;
  double timing_since_s_ = 0.0;  // app time of the last update
};

// where the workspace lives unless --workspace says otherwise: $XDG_DATA_HOME/skilltrainer, or
// ~/.local/share/skilltrainer
std::string DefaultWorkspaceDir();

// "1280x800" -> 1280, 800; false for anything else or sizes outside 64..8192
bool ParseSize(const std::string& text, int* width, int* height);

}  // namespace hst::app
