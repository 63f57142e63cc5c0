// Platform-neutral input for one frame, and how it is written into ImGui 1.86's state-based IO.
// Scripts, the headless driver and tests build FrameInputs; ApplyInput runs after the platform
// backend's NewFrame and before ImGui::NewFrame, so scripted input wins over a real window's.
#pragma once

#include <imgui.h>

#include <cfloat>
#include <string>
#include <vector>

#include "ui/keys.h"

namespace hst::ui {

// clang-format off
struct FrameInput {
  ImVec2 mouse_px{-FLT_MAX, -FLT_MAX};       // pointer, pixels from the top-left; -FLT_MAX = away
  bool mouse_down[3] = {false, false, false};  // left, right, middle held this frame
  float wheel = 0.0f;                        // vertical wheel steps this frame (+ = away from user)
  std::vector<Key> keys_down;                // keys held this frame (modifiers go in the flags)
  bool ctrl = false, shift = false, alt = false;
  std::string text;                          // UTF-8 characters typed this frame
};
// clang-format on

// replace the mouse, keys, modifiers and typed text of io with the given input
void ApplyInput(ImGuiIO& io, const FrameInput& input);

}  // namespace hst::ui
