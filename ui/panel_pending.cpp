#include <imgui.h>

#include "ui/imgui_setup.h"
#include "ui/panels.h"

namespace hst::ui {

namespace {

const char* WhatComes(Screen s) {
  switch (s) {
    case Screen::kTeacher:
      return "Record demonstrations on the Falcon (or the simulated one), fit a Gaussian mixture model with an "
             "estimated number of components, and see the reproduction with its uncertainty in 3-D.";
    case Screen::kTrainee:
      return "Guided, eyes-open, eyes-closed and unguided sessions along the expert's reproduction, each attempt "
             "scored by its log-likelihood under the expert's model.";
    case Screen::kDevice:
      return "Choose and connect a device (simulated, scripted expert, real Falcon, replay), watch the servo loop "
             "rate and the force on the grip.";
    case Screen::kHandSpin:
      return "The same learner on a simulated two-finger hand spinning a disk.";
    case Screen::kGallery: return "";
  }
  return "";
}

}  // namespace

Intents DrawPendingScreen(const Snapshot&, Screen screen) {
  ImGui::PushFont(HeadingFont());
  ImGui::TextUnformatted(ScreenTitle(screen));
  ImGui::PopFont();
  ImGui::Spacing();
  ImGui::PushTextWrapPos(ImGui::GetFontSize() * 40.0f);
  ImGui::TextWrapped("%s", WhatComes(screen));
  ImGui::Spacing();
  ImGui::TextDisabled("This screen is not built yet.");
  ImGui::PopTextWrapPos();
  return {};
}

}  // namespace hst::ui
