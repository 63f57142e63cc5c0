// The widget registry: what scripts and tests may touch, found by stable automation names
// ("teacher.record", "nav.gallery") instead of labels, like a web page's data-testid.
//
// A panel calls Expose("name") right after a widget; with no registry installed (the normal app)
// that is one pointer test. The headless driver, `skilltrainer --script` and the UI tests install
// one and then read item rectangles and flags from the last complete frame. All access to
// imgui_internal.h stays in test_hooks.cpp (also ImGui's error recovery, used by App::Frame).
#pragma once

#include <imgui.h>

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace hst::ui {

// clang-format off
struct ExposedItem {
  ImGuiID id = 0;                            // ImGui item id (0 for plain rectangles)
  ImVec2 min, max;                           // item rectangle, screen pixels
  ImVec2 clip_min, clip_max;                 // the part inside its window's clip rectangle
  bool visible = false;                      // not clipped away or scrolled out of view
  bool disabled = false;                     // inside BeginDisabled()
  bool hovered = false, active = false;      // mouse over it / being pressed or edited
  std::string window;                        // name of the ImGui window it lives in
  long frame = -1;                           // registry frame in which it was last exposed

  // where a click lands: the centre of the visible part
  ImVec2 ClickPoint() const { return {(clip_min.x + clip_max.x) * 0.5f, (clip_min.y + clip_max.y) * 0.5f}; }
};
// clang-format on

class WidgetRegistry {
 public:
  // start collecting a new frame; the previous frame's items become the ones Find() returns
  void BeginFrame();
  void EndFrame();

  // record the last submitted ImGui item under name
  void ExposeLastItem(std::string_view name);
  // record a rectangle that is not an ImGui item (a plot series, a legend entry)
  void ExposeRect(std::string_view name, ImVec2 min, ImVec2 max, bool visible);

  // an item of the last complete frame, nullptr when it was not drawn then; the pointer is valid
  // until the next frame ends (copy the item to keep it)
  const ExposedItem* Find(std::string_view name) const;
  // all names of the last complete frame, sorted (for error messages)
  std::vector<std::string> Names() const;
  long frame() const { return frame_; }

 private:
  std::map<std::string, ExposedItem, std::less<>> building_;
  std::map<std::string, ExposedItem, std::less<>> last_;
  long frame_ = 0;
};

// the registry of the current ImGui context (kept in io.UserData), nullptr when none
void InstallRegistry(WidgetRegistry* registry);
WidgetRegistry* CurrentRegistry();

// Expose the last item / a rectangle in the current registry; no-op without one
void Expose(std::string_view name);
void ExposeRect(std::string_view name, ImVec2 min, ImVec2 max, bool visible = true);

// close every Begin/Push an exception left open in the current frame (ImGui's own error
// recovery, imgui_internal.h); the frame can then be rendered and the next one starts clean
void RecoverImGuiStacks();

}  // namespace hst::ui
