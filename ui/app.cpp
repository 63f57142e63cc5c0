#include "ui/app.h"

#include <imgui.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "ui/scene_renderer.h"
#include "ui/shortcuts.h"
#include "ui/teacher_controller.h"
#include "ui/trainee_controller.h"
#include "ui/test_hooks.h"
#include "ui/widget_plot.h"

namespace hst::ui {

namespace {

constexpr ImGuiWindowFlags kFixedWindow = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                          ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoSavedSettings |
                                          ImGuiWindowFlags_NoBringToFrontOnFocus;

}  // namespace

App::App(AppState initial)
    : state_(std::move(initial)),
      teacher_(std::make_unique<TeacherController>()),
      trainee_(std::make_unique<TraineeController>(teacher_->device())) {}

App::~App() {
  // the session worker first: it holds the device the teacher controller owns
  trainee_.reset();
}

Intents App::DrawUi(const Snapshot& s) {
  Intents intents = ReadShortcuts();
  const ImGuiIO& io = ImGui::GetIO();
  const float font = ImGui::GetFontSize();

  // one full-screen window: sidebar | main area, status bar underneath
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(io.DisplaySize);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::Begin("##root", nullptr, kFixedWindow | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  ImGui::PopStyleVar();
  const float status_h = std::floor(font * 1.9f);
  const float sidebar_w = std::floor(font * 12.5f);
  const float body_h = std::max(1.0f, io.DisplaySize.y - status_h);

  ImGui::PushStyleColor(ImGuiCol_ChildBg, ImVec4(0.07f, 0.075f, 0.09f, 1.0f));
  ImGui::BeginChild("##sidebar", ImVec2(sidebar_w, body_h), false, ImGuiWindowFlags_AlwaysUseWindowPadding |
                                                                        ImGuiWindowFlags_NoScrollbar);
  intents.Merge(DrawSidebar(s));
  ImGui::EndChild();
  ImGui::PopStyleColor();

  ImGui::SameLine(0, 0);
  // the main area: 3-D views own the wheel, so it does not scroll with it
  ImGui::PushStyleColor(ImGuiCol_ChildBg, ImGui::GetStyle().Colors[ImGuiCol_WindowBg]);
  ImGui::BeginChild("##main", ImVec2(std::max(1.0f, io.DisplaySize.x - sidebar_w), body_h), false,
                    ImGuiWindowFlags_AlwaysUseWindowPadding | ImGuiWindowFlags_NoScrollWithMouse);
  switch (s.app.screen) {
    case Screen::kGallery: intents.Merge(DrawGallery(s, &ui_.gallery, renderer_)); break;
    case Screen::kTeacher: intents.Merge(DrawTeacherScreen(s, &ui_.teacher, renderer_)); break;
    case Screen::kTrainee: intents.Merge(DrawTraineeScreen(s, &ui_.trainee, renderer_)); break;
    case Screen::kDevice: intents.Merge(DrawDeviceScreen(s, &ui_.device)); break;
    case Screen::kHandSpin: intents.Merge(DrawSpinPanel(s, &ui_.spin)); break;
    default: intents.Merge(DrawPendingScreen(s, s.app.screen)); break;
  }
  ImGui::EndChild();
  ImGui::PopStyleColor();
  Expose(std::string("screen.") + ScreenName(s.app.screen));

  ImGui::SetCursorPos(ImVec2(0, body_h));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(std::floor(font * 0.6f), 0));
  ImGui::PushStyleColor(ImGuiCol_ChildBg, ImVec4(0.05f, 0.055f, 0.065f, 1.0f));
  ImGui::BeginChild("##status", ImVec2(io.DisplaySize.x, status_h), false,
                    ImGuiWindowFlags_AlwaysUseWindowPadding | ImGuiWindowFlags_NoScrollbar);
  ImGui::SetCursorPosY(std::floor(0.5f * (status_h - ImGui::GetFrameHeight())));
  intents.Merge(DrawStatusBar(s));
  ImGui::EndChild();
  ImGui::PopStyleColor();
  ImGui::PopStyleVar();
  ImGui::End();
  return intents;
}

void App::Frame(double dt_s) {
  ImGuiIO& io = ImGui::GetIO();
  io.DeltaTime = static_cast<float>(dt_s > 0 ? dt_s : 1.0 / 60.0);
  InstallRegistry(registry_);
  if (registry_) registry_->BeginFrame();
  if (renderer_) renderer_->BeginFrame();
  // what the servo loop, the recorder and the fit worker published since the last frame
  teacher_->BeforeFrame(io.DeltaTime, &state_);
  trainee_->BeforeFrame(io.DeltaTime, &state_);
  if (spin_service_) spin_service_->Update(&state_.spin);

  ImGui::NewFrame();
  Intents intents;
  try {
    intents = DrawUi(Snapshot{state_, io.DeltaTime});
  } catch (const std::exception& e) {
    // a panel threw halfway: close what it left open so the next NewFrame does not assert,
    // report it, and keep the app running
    RecoverImGuiStacks();
    plot::AbandonAfterError();
    intents = Intents{};
    intents.status = StatusMessage{std::string("internal error in a panel: ") + e.what(), Severity::kError, 0.0};
    std::fprintf(stderr, "skilltrainer: internal error in a panel: %s\n", e.what());
  }
  ImGui::Render();

  if (registry_) registry_->EndFrame();
  if (renderer_) renderer_->EndFrame();
  ApplyIntents(intents, &state_);
  trainee_->Apply(intents, &state_);
  teacher_->Apply(intents, &state_);
  if (intents.spin.run) StartSpinJob(*intents.spin.run, spin_service_, &state_);
  state_.time_s += io.DeltaTime;
  ++state_.frame;
  last_intents_ = std::move(intents);
}

}  // namespace hst::ui
