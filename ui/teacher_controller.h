// Teacher mode's side effects: the workspace, the connected device (servo loop, recorder), the
// fit worker. App::Frame calls BeforeFrame (collect what the loop and the worker published into
// AppState, run the countdown) before the panels draw, and Apply (turn the frame's intents into
// actions) after them; the panels themselves only read AppState and return intents.
//
// Nothing here waits for the servo loop or a fit: the loop runs on its own thread (or one batch of
// virtual ticks per frame) and the fit on a worker thread whose progress is polled.
#pragma once

#include <memory>
#include <string>

#include "core/workspace.h"
#include "ui/app_state.h"
#include "ui/device_session.h"

namespace hst::ui {

class FitJob;

class TeacherController {
 public:
  TeacherController();
  ~TeacherController();
  TeacherController(const TeacherController&) = delete;
  TeacherController& operator=(const TeacherController&) = delete;

  // once, before the first frame: the workspace (first start copies the bundled skills), the
  // skill list, the device list and the start device. Without a workspace_dir nothing is touched.
  void Start(AppState* state);
  // before each frame's panels: the device snapshot, finished recordings, fit progress, countdown
  void BeforeFrame(double dt_s, AppState* state);
  // after each frame: what the user asked for
  void Apply(const Intents& intents, AppState* state);

  DeviceSession& device() { return device_; }

 private:
  void Post(AppState* state, std::string text, Severity severity = Severity::kInfo);
  void RefreshDeviceList(AppState* state);
  void ConnectDevice(const std::string& spec, AppState* state);
  void UpdateDeviceView(AppState* state);
  void ArmRecordButton(AppState* state);
  void StartRecording(AppState* state);
  void StopRecording(AppState* state);
  void CollectRecordings(AppState* state);
  void DriveExpert(AppState* state);
  void SelectSkill(const std::string& name, AppState* state);
  void ReloadSkill(AppState* state, bool keep_model);
  void StartFit(AppState* state);
  void CollectFit(AppState* state);
  void ApplyDemoIntents(const TeacherIntents& in, AppState* state);

  std::unique_ptr<core::Workspace> workspace_;  // null without a workspace folder
  DeviceSession device_;
  std::unique_ptr<FitJob> fit_;
  bool started_ = false;
  int files_completed_ = 0;                      // recorder count already collected
  int expert_index_ = 0;                         // next performance the scripted expert gives
  double expert_idle_s_ = 1.0;                   // time since the last performance was sent or collected
  bool expert_sent_ = false;                     // a performance was sent and its file is awaited
  bool expert_saw_recording_ = false;            // ... and its recording has started
  double live_last_t_s_ = -1.0;                  // loop time of the last live-path sample
  double recording_t0_s_ = 0.0;                  // loop time the open recording began
};

}  // namespace hst::ui
