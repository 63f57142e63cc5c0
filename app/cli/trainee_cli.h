// Helpers the trainee commands (train, history) and the study share.
#pragma once

#include <string>

#include "app/cli/cli_support.h"
#include "core/pid.h"
#include "core/trainee_session.h"

namespace hst::cli {

// $XDG_DATA_HOME/skilltrainer, else ~/.local/share/skilltrainer
std::string DefaultWorkspace();
// default | paper | paper-literal (usage error otherwise)
core::PidGains PidPreset(const std::string& name);
// simulated and replayed devices run in virtual time, a real Falcon in real time
bool IsVirtualTimeDevice(const std::string& spec);
// one stored trial as JSON: loglik_mean, rmse, dtw, duration_error, ...
Json TrialJson(const core::TrialRecord& trial);

}  // namespace hst::cli
