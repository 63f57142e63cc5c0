// The seam between the 3-D view and OpenGL. ui/scene_renderer_gl.cpp implements it with an FBO per
// view; programs without GL (the UI logic tests) simply have no renderer, and the view draws a
// placeholder. Only code that creates the GL renderer pulls gl* symbols into a program.
#pragma once

#include <imgui.h>

#include <memory>
#include <string>

#include "ui/scene_camera.h"
#include "ui/scene_description.h"

namespace hst::ui {

class SceneRenderer {
 public:
  virtual ~SceneRenderer() = default;

  // called by App around each frame: targets of views not drawn in a frame are released
  virtual void BeginFrame() = 0;
  virtual void EndFrame() = 0;

  // draw the scene for view `view` (one off-screen target per view, width x height framebuffer
  // pixels) and return the texture to show with ImGui::Image(tex, size, {0,1}, {1,0}). Leaves
  // the GL state as the ImGui OpenGL2 backend expects it (no program, VAO, buffers or FBO bound).
  virtual ImTextureID Render(ImGuiID view, const SceneDescription& scene, const OrbitCamera& camera,
                             int width, int height) = 0;

  // GL_RENDERER / GL_VERSION of the context, for the log and golden sidecars
  virtual std::string RendererInfo() const = 0;
};

// the OpenGL renderer (GLSL 1.20 on a compatibility context); needs a current context. nullptr
// and *error filled when the context lacks what it needs.
std::unique_ptr<SceneRenderer> CreateGlSceneRenderer(std::string* error);

}  // namespace hst::ui
