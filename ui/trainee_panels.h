// The Trainee screen: pick or create a trainee, pick a skill (its model and a GMR preview), plan
// and run a session (phase, condition, trials, guidance schedule; start, cancel, resume), watch
// it live in 3-D (or behind the "eyes closed" notice), read each trial's scores with the attempt
// overlaid on the target, and follow the history (Figs. 11-12 of the paper) with its export.
// Each part is a function of the frame's Snapshot adding to the frame's Intents; what they keep
// between frames is view-only state in TraineeView.
#pragma once

#include <imgui.h>

#include "ui/app_state.h"
#include "ui/scene_view.h"

namespace hst::ui {

class SceneRenderer;

// clang-format off
struct TraineeView {
  SceneViewState scene;                      // the 3-D view's camera
  bool naming_trainee = false;               // the "new trainee" field is open
  char new_trainee[72] = {};                 // its text
  bool focus_field = false;                  // give the field that just opened the keyboard
  int shown_trial = -1;                      // the attempt overlaid in 3-D (index into run.results), -1 = latest
};
// clang-format on

Intents DrawTraineeScreen(const Snapshot& s, TraineeView* view, SceneRenderer* renderer);

// the parts, one file each (panel_trainee*.cpp)
// left column: the skill's model and GMR preview, the session plan and its controls, progress
void TraineeSessionControls(const Snapshot& s, Intents* out);
// the 3-D view (target, live grip, attempt overlay) or the eyes-closed notice with its cue
void TraineeLiveView(const Snapshot& s, TraineeView* view, SceneRenderer* renderer, ImVec2 size);
// this session's trials with their scores; clicking one overlays it
void TraineeScoreTable(const Snapshot& s, TraineeView* view, ImVec2 size);
// the history charts per phase and condition with the expected likelihood, the comparison and export
void TraineeHistoryPane(const Snapshot& s, Intents* out, ImVec2 size);

}  // namespace hst::ui
