#include "ui/test_hooks.h"

#include <imgui_internal.h>

#include <algorithm>

namespace hst::ui {

void WidgetRegistry::BeginFrame() {
  building_.clear();
  ++frame_;
}

void WidgetRegistry::EndFrame() { last_.swap(building_); }

void WidgetRegistry::ExposeLastItem(std::string_view name) {
  ImGuiContext& g = *GImGui;
  ExposedItem item;
  item.id = g.LastItemData.ID;
  item.min = g.LastItemData.Rect.Min;
  item.max = g.LastItemData.Rect.Max;
  const ImRect clip = g.CurrentWindow ? g.CurrentWindow->ClipRect : ImRect(item.min, item.max);
  item.clip_min = ImMax(item.min, clip.Min);
  item.clip_max = ImMin(item.max, clip.Max);
  item.visible = ImGui::IsItemVisible() && item.clip_min.x < item.clip_max.x && item.clip_min.y < item.clip_max.y &&
                 g.CurrentWindow && !g.CurrentWindow->Hidden;
  item.disabled = (g.LastItemData.InFlags & ImGuiItemFlags_Disabled) != 0;
  item.hovered = ImGui::IsItemHovered();
  item.active = ImGui::IsItemActive();
  item.window = g.CurrentWindow ? g.CurrentWindow->Name : "";
  item.frame = frame_;
  building_[std::string(name)] = std::move(item);
}

void WidgetRegistry::ExposeRect(std::string_view name, ImVec2 min, ImVec2 max, bool visible) {
  ImGuiContext& g = *GImGui;
  ExposedItem item;
  item.min = min;
  item.max = max;
  const ImRect clip = g.CurrentWindow ? g.CurrentWindow->ClipRect : ImRect(min, max);
  item.clip_min = ImMax(min, clip.Min);
  item.clip_max = ImMin(max, clip.Max);
  item.visible = visible && item.clip_min.x < item.clip_max.x && item.clip_min.y < item.clip_max.y;
  item.window = g.CurrentWindow ? g.CurrentWindow->Name : "";
  item.frame = frame_;
  building_[std::string(name)] = std::move(item);
}

const ExposedItem* WidgetRegistry::Find(std::string_view name) const {
  const auto it = last_.find(name);
  return it == last_.end() ? nullptr : &it->second;
}

std::vector<std::string> WidgetRegistry::Names() const {
  std::vector<std::string> names;
  for (const auto& [name, item] : last_) names.push_back(name);
  return names;
}

void InstallRegistry(WidgetRegistry* registry) { ImGui::GetIO().UserData = registry; }

WidgetRegistry* CurrentRegistry() {
  return ImGui::GetCurrentContext() ? static_cast<WidgetRegistry*>(ImGui::GetIO().UserData) : nullptr;
}

void Expose(std::string_view name) {
  if (WidgetRegistry* r = CurrentRegistry()) r->ExposeLastItem(name);
}

void ExposeRect(std::string_view name, ImVec2 min, ImVec2 max, bool visible) {
  if (WidgetRegistry* r = CurrentRegistry()) r->ExposeRect(name, min, max, visible);
}

void RecoverImGuiStacks() { ImGui::ErrorCheckEndFrameRecover(nullptr); }

}  // namespace hst::ui
