#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "ui/imgui_setup.h"
#include "ui/teacher_panels.h"
#include "ui/test_hooks.h"
#include "ui/widget_gauge.h"
#include "ui/widget_plot.h"

namespace hst::ui {

namespace {

constexpr double kMm = 1000.0;
constexpr double kUs = 1e6;
constexpr double kWheelStep_m = 0.004;  // one wheel notch moves the mouse hand 4 mm in depth

ImVec4 HealthColor(const DeviceView& d) {
  if (!d.connected) return ImGui::GetStyle().Colors[ImGuiCol_TextDisabled];
  if (d.health == "fault" || !d.fault.empty()) return ImGui::ColorConvertU32ToFloat4(plot::palette::kVermillion);
  if (d.health == "homing") return ImGui::ColorConvertU32ToFloat4(plot::palette::kOrange);
  return ImGui::ColorConvertU32ToFloat4(plot::palette::kBluishGreen);
}

// a filled dot in the text line (the font has no U+25CF)
void StatusDot(ImVec4 color) {
  const float h = ImGui::GetTextLineHeight();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  ImGui::Dummy(ImVec2(h, h));
  ImGui::GetWindowDrawList()->AddCircleFilled(ImVec2(p.x + h * 0.5f, p.y + h * 0.5f), h * 0.3f,
                                              ImGui::ColorConvertFloat4ToU32(color));
}

const char* HealthTitle(const DeviceView& d) {
  if (!d.connected) return "not connected";
  if (d.health == "homing") return "homing";
  if (d.health == "fault") return "device fault";
  if (!d.fault.empty()) return "forces off (fault)";
  if (d.recording) return "recording";
  if (d.replaying) return "replaying";
  return "ready";
}

// the device list: one selectable row per device string, unavailable ones greyed with their note
void DeviceList(const DeviceView& d, DeviceScreenView* view, DeviceIntents* out) {
  ImGui::TextDisabled("Devices");
  int highlighted = view->choice;
  if (highlighted < 0)
    for (std::size_t i = 0; i < d.choices.size(); ++i)
      if (d.choices[i].spec == d.spec) highlighted = static_cast<int>(i);
  const float list_h = ImGui::GetContentRegionAvail().y - ImGui::GetFrameHeightWithSpacing() * 2.2f;
  ImGui::BeginChild("##device_list", ImVec2(0, std::max(list_h, 60.0f)), true);
  for (std::size_t i = 0; i < d.choices.size(); ++i) {
    const DeviceChoice& c = d.choices[i];
    ImGui::PushID(static_cast<int>(i));
    const bool connected = d.connected && c.spec == d.spec;
    const std::string label = (connected ? "* " : "  ") + c.spec;
    if (!c.available) ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
    if (ImGui::Selectable(label.c_str(), highlighted == static_cast<int>(i), ImGuiSelectableFlags_AllowDoubleClick)) {
      view->choice = static_cast<int>(i);
      if (ImGui::IsMouseDoubleClicked(0) && c.available) out->connect = c.spec;
    }
    Expose("device.choice." + c.spec);
    if (ImGui::IsItemHovered() && !c.description.empty())
      ImGui::SetTooltip("%s%s%s", c.description.c_str(), c.note.empty() ? "" : "\n", c.note.c_str());
    if (!c.available) ImGui::PopStyleColor();
    ImGui::PopID();
  }
  ImGui::EndChild();
  const bool can_connect = highlighted >= 0 && highlighted < static_cast<int>(d.choices.size()) &&
                           d.choices[highlighted].available;
  ImGui::BeginDisabled(!can_connect);
  if (ImGui::Button("Connect")) out->connect = d.choices[highlighted].spec;
  Expose("device.connect");
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!d.connected);
  if (ImGui::Button("Disconnect")) out->disconnect = true;
  Expose("device.disconnect");
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Refresh")) out->refresh = true;
  Expose("device.refresh");
}

void LoopTiming(const DeviceView& d) {
  ImGui::TextDisabled("Servo loop (%s)", d.realtime ? "real time, own thread" : "virtual time, stepped per frame");
  if (!d.connected) {
    ImGui::TextDisabled("not running");
    return;
  }
  ImGui::Text("rate %.0f Hz", d.rate_Hz);
  Expose("device.rate");
  ImGui::Text("period error  p50 %.0f µs   p99 %.0f µs   max %.0f µs", d.period_error_p50_s * kUs,
              d.period_error_p99_s * kUs, d.period_error_max_s * kUs);
  Expose("device.period_error");
  ImGui::Text("overruns %llu", static_cast<unsigned long long>(d.overruns));
}

}  // namespace

void DeviceStatusLine(const DeviceView& d) {
  StatusDot(HealthColor(d));
  ImGui::SameLine();
  if (!d.connected) ImGui::TextDisabled("No device (F3 to connect one)");
  else
    ImGui::Text("%s  —  %s, %.0f Hz", d.name.c_str(), HealthTitle(d), d.rate_Hz);
  Expose("device.status_line");
}

std::optional<Eigen::Vector3d> GripPad(const char* automation_name, const DeviceView& d, float side_px) {
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const ImVec2 size(side_px, side_px);
  ImGui::InvisibleButton(automation_name, size);
  Expose(automation_name);
  const bool active = ImGui::IsItemActive(), hovered = ImGui::IsItemHovered();
  const Eigen::Vector3d& lo = d.workspace_min_D_m;
  const Eigen::Vector3d& hi = d.workspace_max_D_m;
  // y across (the user's right), z up: the plane in front of the user
  const auto to_px = [&](const Eigen::Vector3d& p) {
    return ImVec2(p0.x + static_cast<float>((p.y() - lo.y()) / (hi.y() - lo.y())) * size.x,
                  p0.y + static_cast<float>((hi.z() - p.z()) / (hi.z() - lo.z())) * size.y);
  };
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(30, 33, 40, 255));
  dl->AddRect(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(140, 145, 158, 255));
  dl->AddLine(ImVec2(p0.x + size.x * 0.5f, p0.y), ImVec2(p0.x + size.x * 0.5f, p0.y + size.y), IM_COL32(70, 74, 84, 255));
  dl->AddLine(ImVec2(p0.x, p0.y + size.y * 0.5f), ImVec2(p0.x + size.x, p0.y + size.y * 0.5f), IM_COL32(70, 74, 84, 255));
  const ImVec2 grip = to_px(d.p_D_m), target = to_px(d.hand_target_D_m);
  if (d.mouse_hand) {
    // where the mouse hand is told to go
    dl->AddLine(ImVec2(target.x - 5, target.y), ImVec2(target.x + 5, target.y), plot::palette::kOrange, 1.5f);
    dl->AddLine(ImVec2(target.x, target.y - 5), ImVec2(target.x, target.y + 5), plot::palette::kOrange, 1.5f);
  }
  // the grip's depth as the dot's size: nearer the user (larger x), larger
  const double depth = std::clamp((d.p_D_m.x() - lo.x()) / (hi.x() - lo.x()), 0.0, 1.0);
  dl->AddCircleFilled(grip, 3.0f + 4.0f * static_cast<float>(depth),
                      d.recording ? plot::palette::kVermillion : plot::palette::kSkyBlue);
  dl->AddText(ImVec2(p0.x + 4, p0.y + 2), IM_COL32(150, 150, 150, 255), "front view (y, z)");
  if (!d.mouse_hand || !d.connected) return std::nullopt;

  Eigen::Vector3d next = d.hand_target_D_m;
  bool moved = false;
  const ImGuiIO& io = ImGui::GetIO();
  if (active) {
    const double u = std::clamp((io.MousePos.x - p0.x) / size.x, 0.0f, 1.0f);
    const double v = std::clamp((io.MousePos.y - p0.y) / size.y, 0.0f, 1.0f);
    next.y() = lo.y() + u * (hi.y() - lo.y());
    next.z() = hi.z() - v * (hi.z() - lo.z());
    moved = true;
  }
  if (hovered && io.MouseWheel != 0.0f) {
    // wheel up pushes the grip away from the user (-x)
    next.x() = std::clamp(next.x() - io.MouseWheel * kWheelStep_m, lo.x(), hi.x());
    moved = true;
  }
  if (moved && next != d.hand_target_D_m) return next;
  return std::nullopt;
}

Intents DrawDeviceScreen(const Snapshot& s, DeviceScreenView* view) {
  Intents intents;
  const DeviceView& d = s.app.device;
  const float font = ImGui::GetFontSize();
  ImGui::PushFont(HeadingFont());
  ImGui::TextUnformatted("Device");
  ImGui::PopFont();
  ImGui::Spacing();

  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float left_w = std::floor(std::min(avail.x * 0.42f, font * 26.0f));
  ImGui::BeginChild("##device_left", ImVec2(left_w, avail.y), false);
  DeviceList(d, view, &intents.device);
  ImGui::EndChild();
  ImGui::SameLine();

  ImGui::BeginChild("##device_right", ImVec2(0, avail.y), false);
  StatusDot(HealthColor(d));
  ImGui::SameLine();
  ImGui::TextColored(HealthColor(d), "%s", HealthTitle(d));
  Expose("device.health");
  ImGui::SameLine();
  ImGui::TextUnformatted(d.connected ? (d.name + "   (" + d.spec + ")").c_str() : "");
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextUnformatted(d.instructions.c_str());
  Expose("device.instructions");
  if (!d.error.empty()) ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(plot::palette::kVermillion), "%s", d.error.c_str());
  ImGui::PopTextWrapPos();
  if (d.connected && !d.fault.empty() && s.app.forces_enabled) {
    if (ImGui::Button("Clear fault and enable forces")) intents.enable_forces = true;
    Expose("device.clear_fault");
  }
  ImGui::Spacing();
  ImGui::Separator();
  LoopTiming(d);
  ImGui::Spacing();
  ImGui::Separator();

  ImGui::TextDisabled("Force on the grip");
  const float gauge_w = std::min(ImGui::GetContentRegionAvail().x, font * 30.0f);
  ForceGauge("device.force", "force", d.f_D_N.norm(), d.max_force_N, gauge_w);
  ImGui::Text("limit now %.1f N (cap %.1f N, device %.1f N)", d.force_limit_N, d.force_cap_N, d.max_force_N);
  float cap = static_cast<float>(d.force_cap_N);
  ImGui::SetNextItemWidth(font * 14.0f);
  if (ImGui::SliderFloat("force cap (N)", &cap, 0.0f, static_cast<float>(d.max_force_N), "%.1f"))
    intents.device.force_cap_N = cap;
  Expose("device.force_cap");
  ImGui::Spacing();
  ImGui::Separator();

  ImGui::TextDisabled("Grip");
  ImGui::Text("x %+6.1f mm   y %+6.1f mm   z %+6.1f mm   buttons %u", d.p_D_m.x() * kMm, d.p_D_m.y() * kMm,
              d.p_D_m.z() * kMm, d.buttons);
  Expose("device.position");
  const float pad = std::floor(std::min(ImGui::GetContentRegionAvail().y - font, font * 16.0f));
  if (pad > font * 4) {
    if (const auto target = GripPad("device.grip_pad", d, pad)) intents.device.hand_target_D_m = *target;
    if (d.mouse_hand) {
      ImGui::SameLine();
      ImGui::TextDisabled("drag to move the hand,\nwheel for depth");
    }
  }
  ImGui::EndChild();
  return intents;
}

}  // namespace hst::ui
