// Trainee mode's 3-D view as plain data: the target (the skill's GMR mean with its
// 2σ tube), the live grip and its path while a trial runs, and the overlay of a finished attempt
// on the target. While an eyes-closed session runs the scene is empty: no path, no grip, no
// attempt (the panel draws the "eyes closed" notice instead). A pure function of the state, so
// tests check it without GL.
#pragma once

#include "ui/app_state.h"
#include "ui/scene_description.h"

namespace hst::ui {

// what the trainee screen's 3-D view shows; `attempt` is the index into run.results of the
// attempt to overlay (-1: the latest)
SceneDescription TraineeScene(const AppState& state, int attempt = -1);

}  // namespace hst::ui
