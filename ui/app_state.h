// The app's state and the two things that cross the panel boundary every frame:
//   Snapshot  what a panel reads (a read-only view of the state at the start of the frame)
//   Intents   what a panel returns (what the user asked for this frame)
// App::Frame draws every panel from one Snapshot, collects their Intents and applies them with
// ApplyIntents after the frame, so no panel ever changes state while others are still drawing.
// AppState holds what the app knows (screen, safety latch, status, session data to come); view-only
// state that no one else needs (a camera, a text buffer) lives in the panel's own UiState struct.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ui/teacher_state.h"
#include "ui/trainee_state.h"
#include "ui/spin_state.h"

namespace hst::ui {

// the top-level screens, in sidebar order
enum class Screen { kTeacher, kTrainee, kDevice, kHandSpin, kGallery };
constexpr Screen kAllScreens[] = {Screen::kTeacher, Screen::kTrainee, Screen::kDevice, Screen::kHandSpin,
                                  Screen::kGallery};

// "teacher", "trainee", "device", "handspin", "gallery": CLI, script and automation names
const char* ScreenName(Screen s);
// "Teacher", "Trainee", "Device", "Hand spinning", "Gallery": what the user reads
const char* ScreenTitle(Screen s);
std::optional<Screen> ParseScreen(std::string_view name);

enum class Severity { kInfo, kWarning, kError };

// clang-format off
struct StatusMessage {
  std::string text;                          // one line for the status bar; empty = nothing
  Severity severity = Severity::kInfo;
  double posted_s = 0.0;                     // AppState::time_s when posted
};

// the canned data's parameters in the widget gallery (so its controls exercise real intents)
enum class GalleryTab { kPlots, kScene };
struct GalleryState {
  GalleryTab tab = GalleryTab::kPlots;
  int chosen_k = 4;                          // the K* marked on the BIC curve
  double expected_loglik = -9.0;             // the expected-likelihood line on the score bars
  bool show_band = true;                     // GMR +-2 sigma band on the x/y/z plot
  double force_N = 2.4;                      // the gauge's demo force
};

struct AppState {
  Screen screen = Screen::kTeacher;          // what the main area shows
  std::string workspace_dir;                 // skills/ and trainees/ live here
  double time_s = 0.0;                       // UI clock: the sum of frame dt (simulated in scripts)
  long frame = 0;                            // frames completed
  bool forces_enabled = true;                // false after an emergency force-off, until re-enabled
  StatusMessage status;                      // latest message for the status bar
  float frame_ms = 0.0f;                     // mean wall time per frame over the last second, set by the host (0 = not yet)
  bool quit_requested = false;               // the window app closes after this frame
  GalleryState gallery;
  std::string assets_dir;                    // bundled skills and gestures (assets/)
  std::string start_device;                  // device spec connected before the first frame; empty = none
  bool realtime_devices = false;             // servo loop on its own 1 kHz thread (interactive window);
                                             // false: virtual time, one batch of ticks per frame (scripts)
  DeviceView device;                         // the connected haptic device (teacher_state.h)
  TeacherState teacher;                      // teacher mode: skill, demos, fit, reproduction
  TraineeState trainee;                      // trainee mode: profiles, skill, sessions, history
  SpinState spin;                            // the hand-spinning screen (ui/spin_state.h)
};

struct Snapshot {
  const AppState& app;                       // the state as of the start of this frame
  double dt_s = 1.0 / 60.0;                  // this frame's time step
};

struct GalleryIntents {
  std::optional<GalleryTab> tab;
  std::optional<int> chosen_k;
  std::optional<double> expected_loglik;
  std::optional<bool> show_band;
  std::optional<double> force_N;
};

struct Intents {
  std::optional<Screen> show_screen;         // switch the main area
  bool force_off = false;                    // emergency: drop every force to zero and latch off
  bool enable_forces = false;                // release the latch (explicit user action only)
  bool quit = false;
  std::optional<StatusMessage> status;       // post a message (posted_s is filled in on apply)
  GalleryIntents gallery;
  DeviceIntents device;
  TeacherIntents teacher;
  TraineeIntents trainee;
  SpinIntents spin;

  // take every request of other that is set (other wins where both are)
  void Merge(const Intents& other);
};
// clang-format on

// the state after this frame's intents; force_off wins over enable_forces in the same frame
void ApplyIntents(const Intents& intents, AppState* state);

// one named value of the state as text, for script assertions (`expect state screen gallery`);
// nullopt for an unknown key. StateKeys() lists the known ones.
std::optional<std::string> StateValue(const AppState& state, std::string_view key);
std::vector<std::string> StateKeys();

}  // namespace hst::ui
