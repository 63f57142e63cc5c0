// Teacher mode's screens: the Teacher screen (skill, demonstrations, recording, fit, 3-D view and
// plots) and the Device screen (choose and connect a device, loop timing, force, grip pad). Each
// is a function of the frame's Snapshot returning Intents; what they keep between frames is
// view-only state in the structs below.
#pragma once

#include <imgui.h>

#include <optional>

#include "ui/app_state.h"
#include "ui/scene_view.h"

namespace hst::ui {

class SceneRenderer;

// clang-format off
struct TeacherView {
  SceneViewState scene;                      // the 3-D view's camera
  bool naming_skill = false;                 // the "new skill" field is open
  char new_skill[72] = {};                   // its text
  bool renaming = false;                     // the "rename demo" field is open
  char rename[72] = {};
  bool focus_field = false;                  // give the field that just opened the keyboard
};

struct DeviceScreenView {
  int choice = -1;                           // the highlighted entry of the device list; -1 = the connected one
};
// clang-format on

Intents DrawTeacherScreen(const Snapshot& s, TeacherView* view, SceneRenderer* renderer);
Intents DrawDeviceScreen(const Snapshot& s, DeviceScreenView* view);

// a front view of the workspace (y across, z up) in which dragging moves the simulated mouse hand
// and the wheel moves it toward (-) or away from (+) the user; registered as automation_name.
// Returns the new hand target when the user moved it this frame.
std::optional<Eigen::Vector3d> GripPad(const char* automation_name, const DeviceView& device, float side_px);

// one line about the device: name, health, loop rate (what the teacher screen shows at the top)
void DeviceStatusLine(const DeviceView& device);

}  // namespace hst::ui
