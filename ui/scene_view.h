// The 3-D view widget: shows a SceneDescription through the scene renderer in a panel, with an
// orbit camera: drag to orbit, wheel to zoom, double-click to reset to a view of the workspace.
#pragma once

#include <imgui.h>

#include "ui/scene_camera.h"
#include "ui/scene_description.h"

namespace hst::ui {

class SceneRenderer;

// clang-format off
struct SceneViewState {
  OrbitCamera camera;                        // the user's view; framed on first use and on reset
  bool framed = false;                       // camera has been fitted to the scene once
};
// clang-format on

// draw the view as one item of `size` pixels (<= 0: the available space minus that). Registered
// as automation_name in the widget registry. Without a renderer, a placeholder is drawn but the
// camera still responds (the logic tests drive it).
void SceneView(const char* automation_name, const SceneDescription& scene, SceneViewState* state,
               SceneRenderer* renderer, ImVec2 size);

}  // namespace hst::ui
