// The app as one object both executables and the tests drive: it owns the AppState, the panels'
// UiState and the per-frame cycle. The host (window app, headless CLI, a test) does the platform
// part of a frame (backend NewFrame, input), calls Frame(), then renders ImGui's draw data.
#pragma once

#include <memory>

#include "ui/app_state.h"
#include "ui/panels.h"

namespace hst::ui {

class SceneRenderer;
class TeacherController;
class TraineeController;
class WidgetRegistry;

class App {
 public:
  explicit App(AppState initial = {});
  ~App();
  App(const App&) = delete;
  App& operator=(const App&) = delete;

  // optional collaborators, owned by the host: the 3-D renderer (none in GL-free tests) and the
  // widget registry (installed by drivers and tests)
  void set_scene_renderer(SceneRenderer* renderer) { renderer_ = renderer; }
  void set_registry(WidgetRegistry* registry) { registry_ = registry; }
  WidgetRegistry* registry() const { return registry_; }
  // the hand-spinning simulation (app/spin_service.h); without one its jobs are refused
  void set_spin_service(SpinService* service) { spin_service_ = service; }

  // one UI frame of dt_s seconds: ImGui::NewFrame, every panel drawn from one Snapshot,
  // ImGui::Render, then the collected intents are applied. io.DisplaySize and the frame's input
  // must already be set.
  void Frame(double dt_s);

  const AppState& state() const { return state_; }
  // for the host only (frame time, workspace): panels never get this
  AppState& host_state() { return state_; }
  const Intents& last_intents() const { return last_intents_; }
  const UiState& ui() const { return ui_; }
  // teacher mode's side effects: workspace, device session, fit worker (ui/teacher_controller.h)
  TeacherController& teacher() { return *teacher_; }
  // trainee mode's side effects: trainee store, session worker on the teacher's device session
  TraineeController& trainee() { return *trainee_; }

 private:
  Intents DrawUi(const Snapshot& snapshot);

  AppState state_;
  UiState ui_;
  Intents last_intents_;
  SceneRenderer* renderer_ = nullptr;
  WidgetRegistry* registry_ = nullptr;
  std::unique_ptr<TeacherController> teacher_;
  std::unique_ptr<TraineeController> trainee_;  // after teacher_: it borrows teacher_'s device
  SpinService* spin_service_ = nullptr;
};

}  // namespace hst::ui
