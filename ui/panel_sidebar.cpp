#include <imgui.h>

#include <string>

#include "ui/imgui_setup.h"
#include "ui/panels.h"
#include "ui/shortcuts.h"
#include "ui/test_hooks.h"
#include "ui/widget_plot.h"

namespace hst::ui {

namespace {

Action ShowAction(Screen s) {
  switch (s) {
    case Screen::kTeacher: return Action::kShowTeacher;
    case Screen::kTrainee: return Action::kShowTrainee;
    case Screen::kDevice: return Action::kShowDevice;
    case Screen::kHandSpin: return Action::kShowHandSpin;
    case Screen::kGallery: return Action::kShowGallery;
  }
  return Action::kShowTeacher;
}

}  // namespace

Intents DrawSidebar(const Snapshot& s) {
  Intents intents;
  const float font = ImGui::GetFontSize();
  ImGui::PushFont(HeadingFont());
  ImGui::TextUnformatted("Skill Trainer");
  ImGui::PopFont();
  ImGui::TextDisabled("haptic skill transfer");
  ImGui::Spacing();
  ImGui::Separator();
  ImGui::Spacing();

  // the screen switcher: one row per screen, its shortcut right-aligned
  const float width = ImGui::GetContentRegionAvail().x;
  for (Screen screen : kAllScreens) {
    const bool selected = s.app.screen == screen;
    ImGui::PushID(ScreenName(screen));
    if (ImGui::Selectable(ScreenTitle(screen), selected, 0, ImVec2(width, std::floor(font * 1.8f))))
      RequestAction(ShowAction(screen), &intents);
    Expose(std::string("nav.") + ScreenName(screen));
    const std::string key = ShortcutLabel(ShowAction(screen));
    const ImVec2 max = ImGui::GetItemRectMax(), min = ImGui::GetItemRectMin();
    const ImVec2 ks = ImGui::CalcTextSize(key.c_str());
    ImGui::GetWindowDrawList()->AddText(ImVec2(max.x - ks.x - 4, std::round(0.5f * (min.y + max.y - ks.y))),
                                        ImGui::GetColorU32(ImGuiCol_TextDisabled), key.c_str());
    ImGui::PopID();
  }

  // safety at the bottom, always visible: the emergency force-off, or the way back
  const float block = font * 5.2f;
  const float y = ImGui::GetWindowHeight() - block - ImGui::GetStyle().WindowPadding.y;
  if (ImGui::GetCursorPosY() < y) ImGui::SetCursorPosY(y);
  ImGui::Separator();
  if (s.app.forces_enabled) {
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(plot::palette::kBluishGreen), "Forces enabled");
    ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.62f, 0.18f, 0.05f, 1.0f));
    ImGui::PushStyleColor(ImGuiCol_ButtonHovered, ImVec4(0.78f, 0.25f, 0.06f, 1.0f));
    ImGui::PushStyleColor(ImGuiCol_ButtonActive, ImVec4(0.90f, 0.30f, 0.08f, 1.0f));
    const std::string label = "Force off (" + ShortcutLabel(Action::kForceOff) + ")";
    if (ImGui::Button(label.c_str(), ImVec2(width, std::floor(font * 2.2f)))) intents.force_off = true;
    Expose("safety.force_off");
    ImGui::PopStyleColor(3);
  } else {
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(plot::palette::kVermillion), "Forces OFF");
    if (ImGui::Button("Enable forces", ImVec2(width, std::floor(font * 2.2f)))) intents.enable_forces = true;
    Expose("safety.enable_forces");
  }
  return intents;
}

}  // namespace hst::ui
