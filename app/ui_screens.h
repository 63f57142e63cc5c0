// What `--screen NAME` means for both executables: one of the app's screens, or a gallery tab.
#pragma once

#include <optional>
#include <string>

#include "ui/app_state.h"

namespace hst::app {

// teacher | trainee | device | handspin | gallery | gallery-scene
std::optional<ui::AppState> InitialStateFor(const std::string& screen, ui::AppState base = {});
// the accepted names, for --help and messages
const char* ScreenChoices();

}  // namespace hst::app
