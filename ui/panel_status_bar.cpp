#include <imgui.h>

#include <cstdio>

#include "ui/panels.h"
#include "ui/test_hooks.h"
#include "ui/widget_plot.h"

namespace hst::ui {

namespace {

ImVec4 SeverityColor(Severity s) {
  switch (s) {
    case Severity::kInfo: return ImGui::GetStyle().Colors[ImGuiCol_Text];
    case Severity::kWarning: return ImGui::ColorConvertU32ToFloat4(plot::palette::kOrange);
    case Severity::kError: return ImGui::ColorConvertU32ToFloat4(plot::palette::kVermillion);
  }
  return ImGui::GetStyle().Colors[ImGuiCol_Text];
}

}  // namespace

Intents DrawStatusBar(const Snapshot& s) {
  const StatusMessage& m = s.app.status;
  ImGui::AlignTextToFramePadding();
  if (m.text.empty()) ImGui::TextDisabled("Ready");
  else ImGui::TextColored(SeverityColor(m.severity), "%s", m.text.c_str());
  Expose("status.message");

  // right-aligned: safety state, then the frame time (machine-dependent: masked in goldens)
  char frame[32];
  if (s.app.frame_ms > 0) std::snprintf(frame, sizeof frame, "%5.1f ms/frame", s.app.frame_ms);
  else std::snprintf(frame, sizeof frame, "-- ms/frame");
  const char* forces = s.app.forces_enabled ? "forces on" : "forces OFF";
  const float spacing = ImGui::GetStyle().ItemSpacing.x * 3;
  // a fixed slot for the frame time, so the safety state never moves with it (a padding space is
  // narrower than a digit in a proportional font)
  const float frame_slot = std::max(ImGui::CalcTextSize("000.0 ms/frame").x, ImGui::CalcTextSize(frame).x);
  const float w = ImGui::CalcTextSize(forces).x + spacing + frame_slot;
  ImGui::SameLine(std::max(ImGui::GetCursorPosX(), ImGui::GetWindowContentRegionMax().x - w));
  ImGui::TextColored(s.app.forces_enabled ? ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]
                                          : ImGui::ColorConvertU32ToFloat4(plot::palette::kVermillion),
                     "%s", forces);
  Expose("status.forces");
  ImGui::SameLine(0, spacing);
  // the whole slot is the exposed item, so a golden's mask covers every frame time
  ImGui::BeginGroup();
  ImGui::TextDisabled("%s", frame);
  const float rest = frame_slot - ImGui::GetItemRectSize().x;
  if (rest > 0) {
    ImGui::SameLine(0, 0);
    ImGui::Dummy(ImVec2(rest, ImGui::GetItemRectSize().y));
  }
  ImGui::EndGroup();
  Expose("status.frame_time");
  return {};
}

}  // namespace hst::ui
