// The trainee history as figures (ui/figure.h): per phase, the mean log-likelihood of every stored
// trial in each condition with the expected-likelihood line (the paper's Figs. 11-12). The same
// specs are drawn in the history pane and rendered to the exported PNG, so both look alike.
#pragma once

#include <vector>

#include "ui/figure.h"
#include "ui/trainee_state.h"

namespace hst::ui {

// the history chart of one phase; automation name "trainee.history.training" / ".playback"
FigureSpec HistoryFigure(const TraineeState& trainee, core::SessionPhase phase);
// both phases, training first (the PNG export's panels)
std::vector<FigureSpec> HistoryFigures(const TraineeState& trainee);

}  // namespace hst::ui
