// The pieces of the hand-spinning screen, one file each (ui/spin_*.cpp), drawn by
// ui/spin_panel.cpp. All of them read the state only.
#pragma once

#include <imgui.h>

#include "core/spin_session.h"
#include "ui/spin_state.h"

namespace hst::ui {

// the chosen learner's profile, nullptr before a fit
const core::LearnedProfile* ChosenProfile(const SpinState& s);

// joint angles (deg) and tip forces (N) against time: demonstrations thin, the profile's GMR mean
// with its +-2 sigma band
void SpinProfilePlots(const SpinState& s, ImVec2 size);
// the latest trial's disk angle against time, phi_d, the camera's frames, the catch trigger
void SpinTrialPlot(const SpinState& s, ImVec2 size);
// T_a and the final-angle error over the ILC iterations (thesis Fig. 5.2)
void SpinIlcPlots(const SpinState& s, ImVec2 size);
// component count by every criterion, Tables 4.1, 5.1, 5.2 beside the thesis
void SpinResultTables(const SpinState& s);

// the hand and the disk seen from above at time_s of the latest trial (or of the first
// demonstration), with the tip forces as arrows
void SpinHandDrawing(const SpinState& s, double time_s, ImVec2 size);

}  // namespace hst::ui
