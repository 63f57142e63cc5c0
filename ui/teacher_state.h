// What teacher mode and the device screen know (part of AppState) and what their panels may ask
// for (part of Intents). Plain data only: ui/teacher_controller.h owns the device, the servo loop,
// the recorder, the fit worker and the workspace, and turns intents into changes of this state.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/demo_set.h"
#include "core/skill_model.h"
#include "core/workspace.h"

namespace hst::ui {

// clang-format off
struct DeviceChoice {
  std::string spec;                          // what MakeDevice takes: sim:mouse, falcon, ...
  std::string description;                   // one line for people
  bool available = true;                     // can be opened now
  std::string note;                          // why not, or what to do
};

// the connected device as the UI sees it, refreshed from the servo loop before every frame
struct DeviceView {
  std::vector<DeviceChoice> choices;         // what the picker offers
  std::string spec;                          // the device connected, empty when none
  std::string name;                          // its DeviceSpec name
  bool connected = false;
  bool realtime = false;                     // servo thread at 1 kHz (false: virtual time, one step per frame)
  bool mouse_hand = false;                   // the UI moves the simulated hand (grip pad)
  bool scripted_expert = false;              // a scripted expert holds the grip (hands-free demos)
  std::string health = "closed";             // closed | ok | homing | fault
  std::string instructions;                  // what the user should do now (homing, faults)
  std::string fault;                         // the latched safety fault, a sentence; empty = none
  bool forces_armed = false;                 // the loop lets force through
  double rate_Hz = 0.0;                      // ticks per second
  double period_error_p50_s = 0.0;           // |interval - period| percentiles, s
  double period_error_p99_s = 0.0;
  double period_error_max_s = 0.0;
  std::uint64_t overruns = 0;
  Eigen::Vector3d p_D_m = Eigen::Vector3d::Zero();  // grip position, m
  Eigen::Vector3d f_D_N = Eigen::Vector3d::Zero();  // force written to the device, N
  Eigen::Vector3d hand_target_D_m = Eigen::Vector3d::Zero();  // where the mouse hand is told to go, m
  double force_limit_N = 0.0;                // the safety limit this tick (ramp x cap)
  double max_force_N = 8.0;                  // the device's ceiling
  double force_cap_N = 4.0;                  // the user's cap
  Eigen::Vector3d workspace_min_D_m = Eigen::Vector3d::Constant(-0.05);
  Eigen::Vector3d workspace_max_D_m = Eigen::Vector3d::Constant(0.05);
  std::uint32_t buttons = 0;                 // grip buttons pressed
  bool recording = false;                    // the recorder is writing a demonstration
  double recording_s = 0.0;                  // length of the open recording, s
  std::vector<Eigen::Vector3d> live_path_D_m;  // the open recording at 100 Hz, for the views
  std::vector<double> live_t_s;              // its times from the start of the recording, s
  bool replaying = false;                    // the device plays a demonstration back (guidance)
  std::string error;                         // why the last connect failed
};

// the skill being worked on, as loaded from the workspace
struct SkillView {
  std::string name;                          // empty = none selected
  core::DemoSet demos;                       // t (s), x, y, z (m)                      (M)
  std::vector<core::DemoFile> files;         // one per demo                            (M)
  std::vector<std::string> discarded;        // demos in the trash (restorable)
  std::optional<core::SkillModel> model;     // the fitted or loaded model
  bool model_on_disk = false;                // model is the one in model.json
  std::string notes;
  std::vector<std::string> problems;         // files skipped when loading (corrupt, unreadable)
};

// the GMR of the model over its input range
struct ReproductionView {
  Eigen::VectorXd t_s;                       // query inputs, s                         (T)
  Eigen::MatrixXd mean_D_m;                  // expected position                       (T x 3)
  std::vector<Eigen::Matrix3d> covariance_m2;  // expected covariance                   (T)
  bool empty() const { return t_s.size() == 0; }
};

enum class KStrategy { kAuto, kDirection, kBicSweep, kBicLambda, kIncremental, kFixed };

struct FitSettings {
  int resample = 100;                        // samples per demo after resampling, T
  int smooth = 5;                            // moving-average window, samples, W
  bool align_dtw = false;                    // align the demos to their medoid first
  KStrategy strategy = KStrategy::kAuto;     // how K is chosen
  double lambda = 0.01;                      // BIC-lambda's penalty scale
  int fixed_k = 5;                           // K for kFixed
  bool operator==(const FitSettings&) const = default;
};

enum class FitStage { kIdle, kRunning, kDone, kFailed, kCancelled };

struct FitView {
  FitStage stage = FitStage::kIdle;
  std::string progress_text;                 // "BIC sweep: K 4 of 12"
  double progress = 0.0;                     // 0..1
  std::string message;                       // the failure, or what the user should know
  std::vector<std::string> notes;            // the pipeline's notes (capped K, EM warnings)
  double seconds = 0.0;                      // wall time of the whole fit, s
};

struct TeacherState {
  std::vector<std::string> skills;           // skills in the workspace, sorted
  SkillView skill;                           // the selected one
  int selected_demo = -1;                    // index into skill.demos, -1 = none
  ReproductionView reproduction;             // of skill.model
  FitSettings fit_settings;
  FitView fit;
  double countdown_s = 0.0;                  // > 0: a recording starts when it reaches 0
  int expert_demos_pending = 0;              // demonstrations the scripted expert still has to give
  std::vector<std::string> workspace_problems;  // set-up problems (read-only folder, ...)
};

struct DeviceIntents {
  std::optional<std::string> connect;        // open this device spec (the current one closes first)
  bool disconnect = false;
  bool refresh = false;                      // list the devices again
  std::optional<Eigen::Vector3d> hand_target_D_m;  // move the mouse hand here
  std::optional<double> force_cap_N;         // the user's force cap
};

struct TeacherIntents {
  std::optional<std::string> select_skill;
  std::optional<std::string> create_skill;
  std::optional<int> select_demo;            // -1 = none
  std::optional<std::string> discard_demo;   // move to the trash
  std::optional<std::string> restore_demo;   // back from the trash
  std::optional<std::pair<std::string, std::string>> rename_demo;  // from, to
  std::optional<std::string> replay_demo;    // play it back on the device
  bool record = false;                       // start the 3-2-1 countdown (or stop a recording)
  bool stop_recording = false;
  std::optional<int> expert_demos;           // the scripted expert gives this many demonstrations
  std::optional<FitSettings> fit_settings;
  bool fit = false;
  bool cancel_fit = false;
  bool save_model = false;
  std::optional<std::string> save_notes;
};
// clang-format on

// take every request of other that is set (other wins where both are)
void MergeInto(DeviceIntents* into, const DeviceIntents& other);
void MergeInto(TeacherIntents* into, const TeacherIntents& other);

// "auto", "direction", "bic", "bic-lambda", "incremental", "fixed" (script and state names)
const char* KStrategyName(KStrategy s);
// what the user reads: "Auto (BIC + direction)", "Direction change", ...
const char* KStrategyTitle(KStrategy s);
// one named value of teacher mode or the device as text, for script assertions
// (`expect state teacher.demos 3`); nullopt for an unknown key
std::optional<std::string> TeacherStateValue(const TeacherState& teacher, const DeviceView& device,
                                             std::string_view key);
std::vector<std::string> TeacherStateKeys();

constexpr KStrategy kAllKStrategies[] = {KStrategy::kAuto,      KStrategy::kDirection,   KStrategy::kBicSweep,
                                         KStrategy::kBicLambda, KStrategy::kIncremental, KStrategy::kFixed};

}  // namespace hst::ui
