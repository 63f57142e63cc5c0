// RenderFigure under a window's context (GLFW + libGL, the window app's GL path), called in the
// middle of an ImGui frame like an "Export PNG" button handler would. Writes the figure to the
// PNG named on the command line; exit code 0 only when the caller's ImGui context, framebuffer
// binding and viewport are as they were. Run under Xvfb by tests/screens/window_figure_test.cpp,
// which compares the PNG with the same figure rendered on OSMesa.
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <cstdio>
#include <exception>
#include <string>

#include "tests/screens/sample_figure.h"
#include "ui/figure_render.h"
#include "ui/image_io.h"
#include "ui/imgui_setup.h"

namespace {

int Fail(const std::string& why) {
  std::fprintf(stderr, "window_figure: %s\n", why.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return Fail("usage: window_figure OUT.png");
  if (!glfwInit()) return Fail("glfwInit failed (no display?)");
  glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
  GLFWwindow* window = glfwCreateWindow(320, 240, "window_figure", nullptr, nullptr);
  if (!window) return Fail("no GLFW window");
  glfwMakeContextCurrent(window);

  ImGuiContext* app = hst::ui::CreateUiContext({}, nullptr);
  ImGui::GetIO().DisplaySize = ImVec2(320, 240);
  ImGui::NewFrame();
  glViewport(3, 4, 200, 100);
  std::string error;
  try {
    const hst::ui::Image image = hst::ui::RenderFigure(hst::test::SampleFigure(), 500, 300);
    if (!hst::ui::WritePng(argv[1], image, &error)) error = "cannot write: " + error;
  } catch (const std::exception& e) {
    error = e.what();
  }
  GLint viewport[4] = {0, 0, 0, 0}, fbo = -1;
  glGetIntegerv(GL_VIEWPORT, viewport);
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &fbo);
  if (error.empty() && ImGui::GetCurrentContext() != app) error = "the app's ImGui context was not restored";
  if (error.empty() && (viewport[0] != 3 || viewport[1] != 4 || viewport[2] != 200 || viewport[3] != 100))
    error = "the viewport was not restored";
  if (error.empty() && fbo != 0) error = "the default framebuffer is no longer bound";
  // the app's frame goes on in its own context
  ImGui::Text("after the export");
  ImGui::Render();
  hst::ui::DestroyUiContext(app);
  glfwDestroyWindow(window);
  glfwTerminate();
  return error.empty() ? 0 : Fail(error);
}
