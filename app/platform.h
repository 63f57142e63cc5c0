// The only seam between the UI and a window system: one class, two link-time implementations
// (Tracy's Backend.hpp pattern). app/platform_glfw.cpp goes into `skilltrainer` (GLFW + libGL),
// app/platform_osmesa.cpp into the headless library (OSMesa, no display). The UI code is the same
// in both; there is no #ifdef HEADLESS anywhere.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ui/image.h"

namespace hst::app {

// one picture type for screenshots and rendered figures (ui/image.h)
using Image = ui::Image;

// clang-format off
struct PlatformOptions {
  int width = 1280;                          // window / off-screen size, pixels
  int height = 800;
  std::string title = "Skill Trainer";
  bool vsync = true;                         // window only: wait for the display on Present
};
// clang-format on

class Platform {
 public:
  Platform();
  ~Platform();
  Platform(const Platform&) = delete;
  Platform& operator=(const Platform&) = delete;

  // create the window or off-screen buffer with a current OpenGL compatibility context
  bool Open(const PlatformOptions& options, std::string* error);
  // the monitor's content scale (1 off-screen)
  float ContentScale() const;
  // attach ImGui's platform backend to the current ImGui context (after it exists)
  void InitImGui();
  void ShutdownImGui();

  // poll window events; false once the user has closed the window
  bool PollEvents();
  // the platform half of ImGui's NewFrame: display size, framebuffer scale, real input
  void NewImGuiFrame();
  // the default framebuffer's size in pixels
  void FramebufferSize(int* width, int* height) const;
  // the frame just rendered, read back before Present
  Image ReadPixels() const;
  // show the frame (swap buffers) or finish it (off-screen)
  void Present();
  // the same image in the window and off-screen requires the same size: true if it is
  bool HasSize(int width, int height) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hst::app
