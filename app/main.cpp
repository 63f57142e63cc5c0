// skilltrainer: the desktop app in a GLFW window (OpenGL through the system libGL).
//
//   skilltrainer [--workspace DIR] [--device SPEC] [--skill NAME] [--screen NAME] [--size WxH] [--scale S]
//   skilltrainer --frames N --screenshot FILE.png      render N frames, save the last, quit
//   skilltrainer --script FILE [--out DIR]             drive the UI with a script, then quit
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "ui/image_io.h"
#include "app/ui_host.h"
#include "app/ui_screens.h"
#include "core/error.h"

namespace {

constexpr int kExitOk = 0, kExitFailure = 1, kExitUsage = 2, kExitBadInput = 3;

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"Haptic Skill Trainer: teach a hand-movement skill through a haptic device"};
  cli.set_version_flag("--version", "skilltrainer 0.1.0");
  std::string workspace = hst::app::DefaultWorkspaceDir(), screen = "teacher", size = "1280x800";
  std::string screenshot, script_path, out_dir = ".", device = "sim:mouse", skill;
  int frames = 0;
  float scale = 0.0f;
  cli.add_option("--workspace", workspace, "workspace folder (skills/, trainees/)")->capture_default_str();
  cli.add_option("--device", device, "device to connect at start (sim:mouse, sim:expert:<gesture>, falcon, ...; "
                                     "\"\" = none)")->capture_default_str();
  cli.add_option("--skill", skill, "skill to open at start (default: the first in the workspace)");
  cli.add_option("--screen", screen, std::string("screen to start on: ") + hst::app::ScreenChoices())
      ->capture_default_str();
  cli.add_option("--size", size, "window size WxH")->capture_default_str();
  cli.add_option("--scale", scale, "UI scale (default: the monitor's content scale)");
  cli.add_option("--frames", frames, "render this many frames with no user input, then quit")
      ->check(CLI::Range(1, 100000));
  cli.add_option("--screenshot", screenshot, "save the last frame as this PNG and quit");
  cli.add_option("--script", script_path, "drive the UI with this script (see README), then quit");
  cli.add_option("--out", out_dir, "where the script's screenshots go")->capture_default_str();
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = cli.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }

  hst::app::HostOptions options;
  if (!hst::app::ParseSize(size, &options.platform.width, &options.platform.height)) {
    std::fprintf(stderr, "skilltrainer: --size must look like 1280x800 (64..8192), got \"%s\"\n", size.c_str());
    return kExitUsage;
  }
  const auto initial = hst::app::InitialStateFor(screen);
  if (!initial) {
    std::fprintf(stderr, "skilltrainer: unknown --screen \"%s\" (%s)\n", screen.c_str(), hst::app::ScreenChoices());
    return kExitUsage;
  }
  options.initial = *initial;
  options.initial.workspace_dir = workspace;
  options.initial.assets_dir = HST_ASSETS_DIR;
  options.initial.start_device = device;
  options.initial.teacher.skill.name = skill;
  options.scale = scale;
  // a batch run (frames, screenshot, script) does not wait for the display, and steps the servo
  // loop in virtual time so it repeats exactly; an interactive run gives the loop its own thread
  const bool batch = frames > 0 || !screenshot.empty() || !script_path.empty();
  options.platform.vsync = !batch;
  options.initial.realtime_devices = !batch;

  try {
    const hst::ui::Script script =
        script_path.empty() ? hst::ui::Script{} : hst::ui::LoadScript(script_path);  // syntax errors first
    hst::app::UiHost host;
    std::string error;
    if (!host.Open(options, &error)) {
      std::fprintf(stderr, "skilltrainer: %s\n", error.c_str());
      return kExitFailure;
    }
    std::fprintf(stderr, "skilltrainer: %s, OpenGL %s\n", host.GlRenderer().c_str(), host.GlVersion().c_str());

    if (!batch) {
      // interactive: real input, real time
      auto last = std::chrono::steady_clock::now();
      while (host.Running()) {
        const auto now = std::chrono::steady_clock::now();
        const double dt = std::clamp(std::chrono::duration<double>(now - last).count(), 1e-4, 0.1);
        last = now;
        host.Frame(nullptr, dt);
      }
      return kExitOk;
    }

    // batch: fixed time steps and scripted input only, so the result matches the headless path
    if (!script.commands.empty()) {
      std::filesystem::create_directories(out_dir);
      const hst::ui::ScriptReport report = host.RunScript(script, out_dir);
      std::printf("ran %d commands in %ld frames", report.commands, report.frames);
      for (const std::string& p : report.screenshots) std::printf("; wrote %s", p.c_str());
      std::printf("\n");
    }
    const hst::ui::FrameInput idle;  // pointer away: the real pointer is ignored
    for (int i = 0; i < frames; ++i) host.Frame(&idle, 1.0 / 60.0);
    if (!screenshot.empty()) {
      const hst::app::Image image = host.Screenshot(idle);
      if (!hst::ui::WritePng(screenshot, image, &error)) {
        std::fprintf(stderr, "skilltrainer: %s\n", error.c_str());
        return kExitFailure;
      }
      std::printf("wrote %s (%dx%d)\n", screenshot.c_str(), image.width, image.height);
    }
    return kExitOk;
  } catch (const hst::core::InputError& e) {
    std::fprintf(stderr, "skilltrainer: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const hst::ui::ScriptFailure& e) {
    std::fprintf(stderr, "skilltrainer: script failed: %s\n", e.what());
    return kExitFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skilltrainer: error: %s\n", e.what());
    return kExitFailure;
  }
}
