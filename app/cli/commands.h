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

// fit | select (app/cli/learning_commands.cpp)
void RegisterLearningCommands(CLI::App& app);
// reproduce | score (app/cli/reproduce_commands.cpp)
void RegisterReproduceCommands(CLI::App& app);
// align | hmm | gmra (app/cli/sequence_commands.cpp)
void RegisterSequenceCommands(CLI::App& app);
// gesture perform | show (app/cli/gesture_commands.cpp)
void RegisterGestureCommands(CLI::App& app);
// demo: the learner end to end on the example skills (app/cli/demo_command.cpp)
void RegisterDemoCommand(CLI::App& app);
// falcon encode | decode | ik | fk | torque | probe | bringup (app/cli/falcon_commands.cpp)
void RegisterFalconCommands(CLI::App& app);
// skilltrainer-cli spin demos|run|catch|ilc|gaiting|study|marker (app/cli/spin_commands.cpp)
void RegisterSpinCommands(CLI::App& app);
// devices | record | guide: haptic devices through the 1 kHz servo loop (app/cli/device_commands.cpp)
void RegisterDeviceCommands(CLI::App& app);
// screenshot, ui: the real UI off-screen (app/cli/ui_commands.cpp)
void RegisterUiCommands(CLI::App& app);

}  // namespace hst::cli
