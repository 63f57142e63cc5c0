// A host with no renderer and no GL at all (ImGui's example_null pattern): the real App, fonts and
// panels, driven by ui::Driver; ImGui builds draw lists that nobody rasterises. Milliseconds per
// test, and it proves the UI logic needs no GL library.
#pragma once

#include <imgui.h>

#include <memory>

#include "ui/app.h"
#include "ui/imgui_setup.h"
#include "ui/input.h"
#include "ui/ui_driver.h"

namespace hst::ui::test {

class NullHost {
 public:
  explicit NullHost(AppState initial = {}, ImVec2 size = {1280, 800}) {
    context_ = CreateUiContext({}, &fonts_);
    ImGui::GetIO().DisplaySize = size;
    app_ = std::make_unique<App>(std::move(initial));
    driver_ = std::make_unique<Driver>(*app_, [this](const FrameInput& input, double dt_s) {
      ApplyInput(ImGui::GetIO(), input);
      app_->Frame(dt_s);
    });
    // new windows are hidden in their first frame: warm up like a user's first look
    driver_->Frames(3);
  }
  ~NullHost() {
    driver_.reset();
    app_.reset();
    DestroyUiContext(context_);
  }
  NullHost(const NullHost&) = delete;
  NullHost& operator=(const NullHost&) = delete;

  App& app() { return *app_; }
  const AppState& state() const { return app_->state(); }
  Driver& driver() { return *driver_; }
  const FontReport& fonts() const { return fonts_; }

 private:
  ImGuiContext* context_ = nullptr;
  FontReport fonts_;
  std::unique_ptr<App> app_;
  std::unique_ptr<Driver> driver_;
};

}  // namespace hst::ui::test
