// Platform for the window app: GLFW with a compatibility OpenGL context from the system libGL
// (GLX; llvmpipe under Xvfb). The ImGui GLFW backend feeds real input; scripted input, when
// given, replaces it after this backend's NewFrame (ui::ApplyInput).
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "app/platform.h"
#include "ui/keys.h"

namespace hst::app {

// ui::Key values are GLFW key codes, so scripts, the headless path and the GLFW backend write the
// same io.KeysDown indices
static_assert(static_cast<int>(ui::Key::kSpace) == GLFW_KEY_SPACE);
static_assert(static_cast<int>(ui::Key::kA) == GLFW_KEY_A && static_cast<int>(ui::Key::kZ) == GLFW_KEY_Z);
static_assert(static_cast<int>(ui::Key::k0) == GLFW_KEY_0);
static_assert(static_cast<int>(ui::Key::kEscape) == GLFW_KEY_ESCAPE);
static_assert(static_cast<int>(ui::Key::kEnd) == GLFW_KEY_END);
static_assert(static_cast<int>(ui::Key::kF1) == GLFW_KEY_F1 && static_cast<int>(ui::Key::kF12) == GLFW_KEY_F12);
static_assert(static_cast<int>(ui::Key::kKeypadEnter) == GLFW_KEY_KP_ENTER);
static_assert(static_cast<int>(ui::Key::kLeftShift) == GLFW_KEY_LEFT_SHIFT);
static_assert(static_cast<int>(ui::Key::kRightAlt) == GLFW_KEY_RIGHT_ALT);

namespace {

std::string g_glfw_error;  // the last GLFW error, for the message of a failed Open

void OnGlfwError(int, const char* description) { g_glfw_error = description ? description : "unknown"; }

}  // namespace

struct Platform::Impl {
  GLFWwindow* window = nullptr;
  bool imgui = false;
};

Platform::Platform() : impl_(std::make_unique<Impl>()) {}

Platform::~Platform() {
  ShutdownImGui();
  if (impl_->window) glfwDestroyWindow(impl_->window);
  if (impl_->window) glfwTerminate();
}

bool Platform::Open(const PlatformOptions& options, std::string* error) {
  glfwSetErrorCallback(OnGlfwError);
  if (!glfwInit()) {
    *error = "cannot open a window: " + g_glfw_error +
             " (no display? run `skilltrainer-cli screenshot` or `skilltrainer-cli ui` for headless use)";
    return false;
  }
  // a compatibility context: the ImGui OpenGL2 backend needs the fixed-function pipeline
  glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_FALSE);
  glfwWindowHint(GLFW_SAMPLES, 0);
  impl_->window = glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
  if (!impl_->window) {
    *error = "cannot create a " + std::to_string(options.width) + "x" + std::to_string(options.height) +
             " OpenGL window: " + g_glfw_error;
    glfwTerminate();
    return false;
  }
  glfwMakeContextCurrent(impl_->window);
  glfwSwapInterval(options.vsync ? 1 : 0);
  return true;
}

float Platform::ContentScale() const {
  float x = 1.0f, y = 1.0f;
  if (impl_->window) glfwGetWindowContentScale(impl_->window, &x, &y);
  return std::clamp(std::max(x, y), 0.5f, 4.0f);
}

void Platform::InitImGui() {
  ImGui_ImplGlfw_InitForOpenGL(impl_->window, true);
  impl_->imgui = true;
}

void Platform::ShutdownImGui() {
  if (!impl_->imgui) return;
  ImGui_ImplGlfw_Shutdown();
  impl_->imgui = false;
}

bool Platform::PollEvents() {
  glfwPollEvents();
  return !glfwWindowShouldClose(impl_->window);
}

void Platform::NewImGuiFrame() { ImGui_ImplGlfw_NewFrame(); }

void Platform::FramebufferSize(int* width, int* height) const {
  glfwGetFramebufferSize(impl_->window, width, height);
}

Image Platform::ReadPixels() const {
  Image image;
  FramebufferSize(&image.width, &image.height);
  const size_t row = static_cast<size_t>(image.width) * 4;
  std::vector<std::uint8_t> bottom_up(row * image.height);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, image.width, image.height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  // GL rows are bottom-up; images are top-down
  image.rgba.resize(bottom_up.size());
  for (int y = 0; y < image.height; ++y)
    std::memcpy(image.rgba.data() + static_cast<size_t>(y) * row,
                bottom_up.data() + static_cast<size_t>(image.height - 1 - y) * row, row);
  return image;
}

void Platform::Present() { glfwSwapBuffers(impl_->window); }

bool Platform::HasSize(int width, int height) const {
  int w = 0, h = 0;
  FramebufferSize(&w, &h);
  return w == width && h == height;
}

}  // namespace hst::app
