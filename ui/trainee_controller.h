// Trainee mode's side effects: the trainee store (profiles, sessions, history), the skill lookup
// and the session worker. App::Frame calls BeforeFrame (collect the worker's progress and stored
// trials into AppState) before the panels draw, and Apply (turn the frame's intents into actions)
// after them, before teacher mode's Apply, so a disconnect or a force-off reaches a running
// session first.
//
// A session borrows the device the app already has: DeviceSession::Lend stops the app's loop and
// hands the open device to the SessionRunner on the worker (its own 1 kHz loop in real time,
// lockstep virtual time in scripts); when the worker ends the device is reclaimed and the app's
// loop starts again. Nothing here waits for the device except a disconnect during a session.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/trainee_store.h"
#include "ui/app_state.h"
#include "ui/device_session.h"
#include "ui/figure.h"
#include "ui/image.h"

namespace hst::ui {

class SessionJob;

// renders figures stacked into one image (ui/figure_render.h's RenderFigurePanels); installed by
// hosts that have a GL context, so the GL-free UI tests link no GL
using FigurePanelsRenderer = Image (*)(const std::vector<FigureSpec>& panels, int width_px, int height_px);

class TraineeController {
 public:
  explicit TraineeController(DeviceSession& device);
  ~TraineeController();
  TraineeController(const TraineeController&) = delete;
  TraineeController& operator=(const TraineeController&) = delete;

  // before each frame's panels: the worker's progress, trail and stored trials (once, first: the
  // trainee and skill lists)
  void BeforeFrame(double dt_s, AppState* state);
  // after each frame: what the user asked for
  void Apply(const Intents& intents, AppState* state);

  void set_figure_renderer(FigurePanelsRenderer renderer) { render_figures_ = renderer; }

  // a session worker is running (or ending)
  bool busy() const { return job_ != nullptr; }

 private:
  void Start(AppState* state);
  void Post(AppState* state, std::string text, Severity severity = Severity::kInfo);
  void SelectTrainee(const std::string& name, AppState* state);
  void SelectSkill(const std::string& name, AppState* state);
  void ReloadHistory(AppState* state);
  void FindResumable(AppState* state);
  void StartSession(bool resume, AppState* state);
  void CollectJob(AppState* state);
  void FinishJob(AppState* state);
  void ExportCsv(AppState* state);
  void ExportPng(AppState* state);

  DeviceSession& device_;
  std::unique_ptr<core::TraineeStore> store_;  // null without a workspace folder
  std::unique_ptr<SessionJob> job_;
  FigurePanelsRenderer render_figures_ = nullptr;  // null: no PNG export in this host
  bool started_ = false;
  bool stopping_ = false;                        // cancel or force-off sent; waiting for the worker
};

}  // namespace hst::ui
