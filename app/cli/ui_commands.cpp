// skilltrainer-cli screenshot | ui: the real UI off-screen (OSMesa), no display needed.
//
//   skilltrainer-cli screenshot --screen gallery [--workspace DIR] [--skill NAME] [--device SPEC]
//                               [--size 1280x800] [--frames N] --out FILE.png
//   skilltrainer-cli ui --script FILE --out DIR [--size 1280x800] [--screen NAME] [--workspace DIR]
//                       [--skill NAME] [--device SPEC]
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/cli/commands.h"
#include "ui/image_io.h"
#include "app/ui_host.h"
#include "app/ui_screens.h"

namespace hst::cli {

namespace {

// what the app starts with: workspace, skill, device
struct StartArgs {
  std::string workspace;
  std::string skill;
  std::string device = "sim:mouse";
};

struct ScreenshotArgs {
  std::string screen = "gallery";
  std::string size = "1280x800";
  StartArgs start;
  std::string out;
  int frames = 0;
  bool json = false;
};

struct UiArgs {
  std::string script;
  std::string out;
  std::string size = "1280x800";
  std::string screen = "teacher";
  StartArgs start;
  bool json = false;
};

// usage errors (exit 2) for malformed sizes and unknown screens, before anything runs
const CLI::Validator kSize(
    [](std::string& s) {
      int w = 0, h = 0;
      return app::ParseSize(s, &w, &h) ? std::string() : "must look like 1280x800 (64..8192 each)";
    },
    "WxH");
const CLI::Validator kScreen(
    [](std::string& s) {
      return app::InitialStateFor(s) ? std::string() : std::string("must be one of ") + app::ScreenChoices();
    },
    "SCREEN");

// the host for a headless run (arguments already validated), or an exception with the reason
std::unique_ptr<app::UiHost> OpenHost(const std::string& screen, const std::string& size, const StartArgs& start) {
  app::HostOptions options;
  app::ParseSize(size, &options.platform.width, &options.platform.height);
  options.initial = *app::InitialStateFor(screen);
  options.initial.workspace_dir = start.workspace.empty() ? app::DefaultWorkspaceDir() : start.workspace;
  options.initial.assets_dir = HST_ASSETS_DIR;
  options.initial.start_device = start.device;
  options.initial.teacher.skill.name = start.skill;
  // virtual time: the servo loop steps with the frames, so a run repeats exactly
  options.initial.realtime_devices = false;
  options.scale = 1.0f;
  auto host = std::make_unique<app::UiHost>();
  std::string error;
  if (!host->Open(options, &error)) throw std::runtime_error(error);
  return host;
}

nlohmann::json RendererJson(app::UiHost& host) {
  return {{"gl_renderer", host.GlRenderer()},
          {"gl_version", host.GlVersion()},
          {"font", host.fonts().fallback ? "built-in" : host.fonts().path}};
}

void RunScreenshot(const ScreenshotArgs& a) {
  auto host = OpenHost(a.screen, a.size, a.start);
  // N fixed frames when asked (what the window app's --frames does), else until stable
  int frames = a.frames;
  if (frames > 0) {
    const ui::FrameInput idle;
    for (int i = 0; i < frames; ++i) host->Frame(&idle, 1.0 / 60.0);
  } else {
    frames = host->Settle();
  }
  const app::Image image = host->Screenshot();
  std::string error;
  if (!ui::WritePng(a.out, image, &error)) throw std::runtime_error(error);
  if (a.json) {
    nlohmann::json j = {{"out", a.out}, {"screen", a.screen}, {"width", image.width}, {"height", image.height},
                        {"frames", frames + 1}};
    j.update(RendererJson(*host));
    std::puts(j.dump().c_str());
  } else {
    std::printf("wrote %s (%dx%d, screen %s, %d frames, %s)\n", a.out.c_str(), image.width, image.height,
                a.screen.c_str(), frames + 1, host->GlRenderer().c_str());
  }
}

int RunUi(const UiArgs& a) {
  const ui::Script script = ui::LoadScript(a.script);  // syntax errors before any GL work
  std::filesystem::create_directories(a.out);
  auto host = OpenHost(a.screen, a.size, a.start);
  try {
    const ui::ScriptReport r = host->RunScript(script, a.out);
    if (a.json) {
      nlohmann::json j = {{"ok", true}, {"commands", r.commands}, {"frames", r.frames}, {"screenshots", r.screenshots},
                          {"screen", ui::ScreenName(host->app().state().screen)}};
      j.update(RendererJson(*host));
      std::puts(j.dump().c_str());
    } else {
      std::printf("ran %s: %d commands, %ld frames (%.2f s simulated)\n", a.script.c_str(), r.commands, r.frames,
                  r.frames / 60.0);
      for (const std::string& p : r.screenshots) std::printf("  wrote %s\n", p.c_str());
    }
    return kExitOk;
  } catch (const ui::ScriptFailure& e) {
    if (a.json) std::puts(nlohmann::json({{"ok", false}, {"error", e.what()}}).dump().c_str());
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitFailure;
  }
}

}  // namespace

namespace {

void AddStartOptions(CLI::App* sub, StartArgs* a) {
  sub->add_option("--workspace", a->workspace, "workspace folder (default: $XDG_DATA_HOME/skilltrainer)");
  sub->add_option("--skill", a->skill, "skill to open (default: the first in the workspace)");
  sub->add_option("--device", a->device, "device connected at start (\"\" = none)")->capture_default_str();
}

}  // namespace

void RegisterUiCommands(CLI::App& app) {
  auto shot = std::make_shared<ScreenshotArgs>();
  CLI::App* s = app.add_subcommand("screenshot", "render one screen of the UI off-screen (OSMesa) into a PNG");
  s->add_option("--screen", shot->screen, std::string("screen: ") + app::ScreenChoices())
      ->check(kScreen)
      ->capture_default_str();
  s->add_option("--size", shot->size, "image size WxH")->check(kSize)->capture_default_str();
  AddStartOptions(s, &shot->start);
  s->add_option("--frames", shot->frames, "render exactly N frames first (default: until the picture is stable)")
      ->check(CLI::Range(1, 100000));
  s->add_option("--out", shot->out, "PNG file to write")->required();
  s->add_flag("--json", shot->json, "print one JSON object instead of text");
  s->callback([shot] { RunScreenshot(*shot); });

  auto ui_args = std::make_shared<UiArgs>();
  CLI::App* u = app.add_subcommand("ui", "drive the real UI off-screen with a script: clicks, keys, typing, "
                                         "waits, screenshots, assertions");
  u->add_option("--script", ui_args->script, "script file (format: README, The app)")->required();
  u->add_option("--out", ui_args->out, "folder for the script's screenshots (created)")->required();
  u->add_option("--size", ui_args->size, "window size WxH")->check(kSize)->capture_default_str();
  u->add_option("--screen", ui_args->screen, std::string("screen to start on: ") + app::ScreenChoices())
      ->check(kScreen)
      ->capture_default_str();
  AddStartOptions(u, &ui_args->start);
  u->add_flag("--json", ui_args->json, "print one JSON object instead of text");
  u->callback([ui_args] {
    const int code = RunUi(*ui_args);
    if (code != kExitOk) throw CLI::RuntimeError(code);
  });
}

}  // namespace hst::cli
