// The "Hand spinning" screen (issue 6): the thesis' experiment on the simulated two-finger hand.
//
//   left    controls (record demonstrations, learner and K, fit, run, phi_d, ILC, catch, finger
//           gaiting, the whole study) and a top-view drawing of the hand and the disk at a chosen
//           time of the latest trial, with the tip forces
//   right   tabs: Profiles (joint angles and tip forces against time: the demonstrations and the
//           chosen learner's GMR mean with its +-2 sigma band), Trial (disk angle against time
//           with phi_d, the camera's frames and the catch trigger; the ILC of T_a over
//           iterations), Results (component count by every criterion, Tables 4.1, 5.1, 5.2
//           beside the thesis' numbers)
//
// Automation names start with "spin." (spin.record, spin.fit, spin.run, spin.ilc, spin.catch,
// spin.gaiting, spin.study, spin.method.<i>, spin.k, spin.criterion, spin.target, spin.tab.*,
// spin.angles, spin.forces, spin.trial_plot, spin.ilc_plot, spin.hand, spin.table.*).
#pragma once

#include <optional>

#include "ui/app_state.h"

namespace hst::ui {

// clang-format off
struct SpinView {                            // what the panel keeps between frames
  double time_s = -1.0;                      // the hand drawing's time; < 0 = the trial's end
  bool playing = false;                      // the drawing advances with the UI clock
  long results_seen = -1;                    // SpinState::results last seen (resets the time)
  std::optional<SpinTab> synced_tab;         // the state's tab that ImGui shows (a job may change it)
};
// clang-format on

Intents DrawSpinPanel(const Snapshot& s, SpinView* view);

// hand a requested job to the service (App::Frame, after the intents are applied): marks the
// state busy, or posts why the job cannot run
void StartSpinJob(SpinJob job, SpinService* service, AppState* state);

}  // namespace hst::ui
