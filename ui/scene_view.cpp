#include "ui/scene_view.h"

#include <cmath>

#include "ui/scene_renderer.h"
#include "ui/test_hooks.h"

namespace hst::ui {

namespace {

OrbitCamera CameraFor(const SceneDescription& scene) {
  Eigen::Vector3d lo, hi;
  SceneBounds(scene, &lo, &hi);
  return FrameBox(lo.cast<float>(), hi.cast<float>());
}

}  // namespace

void SceneView(const char* automation_name, const SceneDescription& scene, SceneViewState* state,
               SceneRenderer* renderer, ImVec2 size) {
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  if (size.x <= 0) size.x = avail.x + size.x;
  if (size.y <= 0) size.y = avail.y + size.y;
  size = ImVec2(std::floor(std::max(size.x, 16.0f)), std::floor(std::max(size.y, 16.0f)));
  if (!state->framed) {
    state->camera = CameraFor(scene);
    state->framed = true;
  }

  ImGui::PushID(automation_name);
  const ImGuiID view_id = ImGui::GetID("##scene");
  ImGui::InvisibleButton("##scene", size, ImGuiButtonFlags_MouseButtonLeft);
  Expose(automation_name);
  const ImVec2 min = ImGui::GetItemRectMin(), max = ImGui::GetItemRectMax();
  const ImGuiIO& io = ImGui::GetIO();
  // camera input: drag orbits, wheel zooms, double-click resets
  if (ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Left, 0.0f))
    Orbit(&state->camera, io.MouseDelta.x, io.MouseDelta.y);
  if (ImGui::IsItemHovered() && io.MouseWheel != 0.0f) Zoom(&state->camera, io.MouseWheel);
  if (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) state->camera = CameraFor(scene);

  ImDrawList* dl = ImGui::GetWindowDrawList();
  if (renderer && ImGui::IsItemVisible()) {
    const int w = static_cast<int>(std::lround(size.x * io.DisplayFramebufferScale.x));
    const int h = static_cast<int>(std::lround(size.y * io.DisplayFramebufferScale.y));
    const ImTextureID tex = renderer->Render(view_id, scene, state->camera, w, h);
    // GL textures are bottom-up: flip v
    if (tex) dl->AddImage(tex, min, max, ImVec2(0, 1), ImVec2(1, 0));
  } else {
    const auto& bg = scene.background;
    dl->AddRectFilled(min, max, ImGui::ColorConvertFloat4ToU32(ImVec4(bg.r, bg.g, bg.b, 1.0f)));
    const char* note = "3-D view (no renderer)";
    const ImVec2 ts = ImGui::CalcTextSize(note);
    dl->AddText(ImVec2(std::round(0.5f * (min.x + max.x - ts.x)), std::round(0.5f * (min.y + max.y - ts.y))),
                IM_COL32(150, 150, 150, 255), note);
  }
  dl->AddRect(min, max, IM_COL32(255, 255, 255, 40));
  ImGui::PopID();
}

}  // namespace hst::ui
