#include "ui/widget_gauge.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ui/test_hooks.h"
#include "ui/widget_plot.h"

namespace hst::ui {

ImU32 ForceZoneColor(double force_N, double limit_N) {
  const double f = std::abs(force_N);
  if (f > limit_N) return plot::palette::kVermillion;
  if (f > 0.6 * limit_N) return plot::palette::kOrange;
  return plot::palette::kBluishGreen;
}

void ForceGauge(const char* automation_name, const char* label, double force_N, double limit_N, float width) {
  const float font = ImGui::GetFontSize();
  if (width <= 0) width = ImGui::GetContentRegionAvail().x + width;
  width = std::floor(std::max(width, 8 * font));
  const float height = std::floor(font * 2.6f);
  ImGui::Dummy(ImVec2(width, height));
  Expose(automation_name);
  const ImVec2 min = ImGui::GetItemRectMin();
  ImDrawList* dl = ImGui::GetWindowDrawList();

  // the label and the reading on the first line
  char reading[64];
  std::snprintf(reading, sizeof reading, "%.1f N / %.1f N", std::abs(force_N), limit_N);
  dl->AddText(min, ImGui::GetColorU32(ImGuiCol_Text), label);
  const float rw = ImGui::CalcTextSize(reading).x;
  dl->AddText(ImVec2(std::round(min.x + width - rw), min.y), ForceZoneColor(force_N, limit_N), reading);

  // the bar on the second: scale to 125% of the limit so overshoot is visible
  const float bar_y0 = std::floor(min.y + font * 1.3f), bar_y1 = std::floor(min.y + height - font * 0.3f);
  const double full = 1.25 * limit_N;
  const auto x_of = [&](double f) { return std::round(min.x + static_cast<float>(std::clamp(f / full, 0.0, 1.0)) * width); };
  dl->AddRectFilled(ImVec2(min.x, bar_y0), ImVec2(min.x + width, bar_y1), IM_COL32(255, 255, 255, 25), 2.0f);
  dl->AddRectFilled(ImVec2(min.x, bar_y0), ImVec2(x_of(std::abs(force_N)), bar_y1), ForceZoneColor(force_N, limit_N),
                    2.0f);
  // the limit mark
  const float lx = x_of(limit_N) + 0.5f;
  dl->AddLine(ImVec2(lx, bar_y0 - 3), ImVec2(lx, bar_y1 + 3), IM_COL32(255, 255, 255, 200), 1.0f);
}

}  // namespace hst::ui
