#include "ui/ui_driver.h"

#include <imgui.h>

#include <cfloat>
#include <cmath>
#include <cstdint>

#include "ui/app.h"

namespace hst::ui {

namespace {

void Mix(std::uint64_t* h, const void* data, size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < bytes; ++i) *h = (*h ^ p[i]) * 1099511628211ull;
}

}  // namespace

std::uint64_t DrawDataHash() {
  std::uint64_t h = 1469598103934665603ull;
  const ImDrawData* d = ImGui::GetDrawData();
  if (!d || !d->Valid) return h;
  for (int l = 0; l < d->CmdListsCount; ++l) {
    const ImDrawList* list = d->CmdLists[l];
    Mix(&h, list->VtxBuffer.Data, static_cast<size_t>(list->VtxBuffer.Size) * sizeof(ImDrawVert));
    Mix(&h, list->IdxBuffer.Data, static_cast<size_t>(list->IdxBuffer.Size) * sizeof(ImDrawIdx));
    for (const ImDrawCmd& c : list->CmdBuffer) {
      Mix(&h, &c.ClipRect, sizeof c.ClipRect);
      Mix(&h, &c.TextureId, sizeof c.TextureId);
      Mix(&h, &c.ElemCount, sizeof c.ElemCount);
    }
  }
  return h;
}

Driver::Driver(App& app, FrameFn frame, double dt_s) : app_(app), frame_(std::move(frame)), dt_s_(dt_s) {
  app_.set_registry(&registry_);
}

Driver::~Driver() { app_.set_registry(nullptr); }

void Driver::Step() {
  frame_(input_, dt_s_);
  ++frames_run_;
  // one-shot input lasts one frame
  input_.wheel = 0.0f;
  input_.text.clear();
}

void Driver::Frames(int n) {
  for (int i = 0; i < n; ++i) Step();
}

void Driver::Seconds(double s) { Frames(static_cast<int>(std::ceil(s / dt_s_ - 1e-9))); }

void Driver::MoveAway() { input_.mouse_px = ImVec2(-FLT_MAX, -FLT_MAX); }

int Driver::Settle(int max_frames) {
  MoveAway();
  Step();
  std::uint64_t last = DrawDataHash();
  int run = 1;
  while (run < max_frames) {
    Step();
    ++run;
    const std::uint64_t h = DrawDataHash();
    if (h == last) break;
    last = h;
  }
  return run;
}

const ExposedItem& Driver::Item(std::string_view name) const {
  if (const ExposedItem* item = registry_.Find(name)) return *item;
  // name the neighbours: same prefix up to the last dot
  const std::string_view prefix = name.substr(0, name.rfind('.') == std::string_view::npos ? 0 : name.rfind('.') + 1);
  std::string similar;
  int shown = 0;
  for (const std::string& n : registry_.Names()) {
    if (!prefix.empty() && n.compare(0, prefix.size(), prefix) != 0) continue;
    if (shown++ < 12) similar += (similar.empty() ? "" : ", ") + n;
  }
  throw DriverError("no widget named \"" + std::string(name) + "\" in the last frame" +
                    (similar.empty() ? std::string() : " (there are: " + similar + (shown > 12 ? ", ..." : "") + ")"));
}

const ExposedItem& Driver::Target(std::string_view name) {
  // a window or tab bar that just appeared needs a frame or two before its items are laid out
  const auto ready = [&] {
    const ExposedItem* item = registry_.Find(name);
    return item && item->visible;
  };
  for (int i = 0; i < 3 && !ready(); ++i) Step();
  const ExposedItem& item = Item(name);
  if (!item.visible) throw DriverError("widget \"" + std::string(name) + "\" is not visible");
  if (item.disabled) throw DriverError("widget \"" + std::string(name) + "\" is disabled");
  return item;
}

void Driver::ResetDoubleClick() {
  ImGuiIO& io = ImGui::GetIO();
  for (double& t : io.MouseClickedTime) t = -FLT_MAX;
}

void Driver::Click(std::string_view name, int button) {
  const ImVec2 p = Target(name).ClickPoint();
  const int b = std::clamp(button, 0, 2);
  input_.mouse_px = p;
  Step();
  ResetDoubleClick();
  input_.mouse_down[b] = true;
  Step();
  input_.mouse_down[b] = false;
  Step();
  Step();
}

void Driver::DoubleClick(std::string_view name) {
  const ImVec2 p = Target(name).ClickPoint();
  input_.mouse_px = p;
  Step();
  ResetDoubleClick();
  for (int i = 0; i < 2; ++i) {
    input_.mouse_down[0] = true;
    Step();
    input_.mouse_down[0] = false;
    Step();
  }
  Step();
}

void Driver::Hover(std::string_view name) {
  input_.mouse_px = Target(name).ClickPoint();
  Step();
  Step();
}

void Driver::Drag(std::string_view name, ImVec2 delta_px, int steps) {
  const ImVec2 start = Target(name).ClickPoint();
  steps = std::max(1, steps);
  input_.mouse_px = start;
  Step();
  ResetDoubleClick();
  input_.mouse_down[0] = true;
  Step();
  for (int i = 1; i <= steps; ++i) {
    const float f = static_cast<float>(i) / steps;
    input_.mouse_px = ImVec2(start.x + delta_px.x * f, start.y + delta_px.y * f);
    Step();
  }
  input_.mouse_down[0] = false;
  Step();
  Step();
}

void Driver::Scroll(std::string_view name, float wheel_steps) {
  input_.mouse_px = Target(name).ClickPoint();
  Step();
  input_.wheel = wheel_steps;
  Step();
  Step();
}

void Driver::Press(const Chord& chord) {
  input_.keys_down = {chord.key};
  input_.ctrl = chord.ctrl;
  input_.shift = chord.shift;
  input_.alt = chord.alt;
  Step();
  input_.keys_down.clear();
  input_.ctrl = input_.shift = input_.alt = false;
  Step();
}

void Driver::Type(std::string_view text) {
  input_.text = std::string(text);
  Step();
  Step();
}

}  // namespace hst::ui
