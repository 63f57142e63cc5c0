// skilltrainer-cli: the learning core, the devices and the headless UI from a terminal.
#include <cerrno>
#include <cstdio>
#include <exception>

#include "app/cli/commands.h"
#include "core/atomic_file.h"
#include "core/error.h"

int main(int argc, char** argv) {
  CLI::App app{"Haptic Skill Trainer command line: learn, reproduce and score hand-movement skills"};
  app.set_version_flag("--version", "skilltrainer-cli 0.1.0");
  app.require_subcommand(0, 1);
  hst::cli::RegisterLearningCommands(app);
  hst::cli::RegisterReproduceCommands(app);
  hst::cli::RegisterSequenceCommands(app);
  hst::cli::RegisterGestureCommands(app);
  hst::cli::RegisterDemoCommand(app);
  hst::cli::RegisterFalconCommands(app);
  hst::cli::RegisterDeviceCommands(app);
  hst::cli::RegisterSpinCommands(app);
  hst::cli::RegisterUiCommands(app);
  hst::cli::RegisterTraineeCommands(app);
  hst::cli::RegisterStudyCommands(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return hst::cli::kExitUsage;
  } catch (const hst::core::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return hst::cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return hst::cli::kExitFailure;
  }
  if (argc == 1) std::puts(app.help().c_str());
  // a full disk or closed pipe behind stdout must not pass for success (`... --json > out.json`)
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "error: cannot write the output (stdout): %s\n",
                 hst::core::DescribeFileError(errno != 0 ? errno : EIO).c_str());
    return hst::cli::kExitFailure;
  }
  return hst::cli::kExitOk;
}
