// skilltrainer-cli: one Register* function per group of subcommands, each in its own file.
//
// Conventions every subcommand follows:
//   - a human-readable report on stdout by default, `--json` for one machine-readable object
//   - exit codes: 0 ok, 2 usage error, 3 bad input (a file, a model, a value), 1 anything else
//   - bad input is thrown as hst::core::InputError and reported by main() with the file and line
#pragma once

#include <CLI/CLI.hpp>

namespace hst::cli {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
constexpr int kExitBadInput = 3;

// screenshot, ui: the real UI off-screen (app/cli/ui_commands.cpp)
void RegisterUiCommands(CLI::App& app);

}  // namespace hst::cli
