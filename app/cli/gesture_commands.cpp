// skilltrainer-cli gesture: show a gesture definition, perform it as human-like demonstrations.
#include <cstdio>
#include <memory>

#include "app/cli/cli_support.h"
#include "app/cli/commands.h"
#include "core/csv_io.h"
#include "core/gesture.h"

namespace hst::cli {

namespace {

struct PerformOptions {
  std::string gesture;
  int demos = 5;
  unsigned long long seed = 1;
  double rate_Hz = 100.0;
  double variability = 1.0;
  int decimals = 6;
  std::string out;
  bool folder = false;
  bool json = false;
};

void RunPerform(const PerformOptions& o) {
  const core::Gesture gesture = core::LoadGesture(o.gesture);
  const core::HumanVariability variability = core::HumanVariability().Scaled(o.variability);
  const core::DemoSet set = core::PerformDemos(gesture, o.demos, o.seed, variability, o.rate_Hz);
  const core::CsvWriteOptions write{.decimals = o.decimals, .demo_column = true};
  if (o.folder)
    core::WriteDemoSetFolder(o.out, set, write);
  else
    core::WriteDemoSetCsv(o.out, set, write);

  Json samples = Json::array(), durations = Json::array();
  for (const core::Demonstration& d : set.demos) {
    samples.push_back(d.samples());
    durations.push_back(d.input(d.samples() - 1) - d.input(0));
  }
  if (o.json) {
    PrintJson({{"gesture", gesture.name},
               {"demos", o.demos},
               {"seed", o.seed},
               {"rate_Hz", o.rate_Hz},
               {"variability", o.variability},
               {"out", o.out},
               {"samples", samples},
               {"durations_s", durations}});
    return;
  }
  std::printf("gesture   %s: %zu strokes, nominal %.2f s\n", gesture.name.c_str(), gesture.strokes.size(),
              gesture.NominalDuration_s());
  std::printf("performed %d demos, seed %llu, variability x%.2f, %.0f Hz\n", o.demos, o.seed, o.variability, o.rate_Hz);
  for (int m = 0; m < set.demo_count(); ++m)
    std::printf("  demo %d: %.2f s, %d samples\n", m + 1, durations[m].get<double>(), set.demos[m].samples());
  std::printf("wrote     %s\n", o.out.c_str());
}

void RunShow(const std::string& path, bool json) {
  const core::Gesture g = core::LoadGesture(path);
  if (json) {
    std::printf("%s", core::GestureToJson(g).c_str());
    return;
  }
  std::printf("%s: %s\n", g.name.c_str(), g.description.c_str());
  std::printf("start (%+.3f, %+.3f, %+.3f) m, rest %.2f s before, %.2f s after, dwell %.2f s at turns\n", g.start_m.x(),
              g.start_m.y(), g.start_m.z(), g.rest_before_s, g.rest_after_s, g.dwell_s);
  Eigen::Vector3d from = g.start_m;
  for (std::size_t i = 0; i < g.strokes.size(); ++i) {
    const core::GestureStroke& s = g.strokes[i];
    std::printf("  %zu. %-16s to (%+.3f, %+.3f, %+.3f) m  %.1f mm in %.2f s\n", i + 1, s.name.c_str(), s.to_m.x(),
                s.to_m.y(), s.to_m.z(), 1000.0 * (s.to_m - from).norm(), s.duration_s);
    from = s.to_m;
  }
  std::printf("nominal duration %.2f s\n", g.NominalDuration_s());
}

}  // namespace

void RegisterGestureCommands(CLI::App& app) {
  CLI::App* gesture = app.add_subcommand("gesture", "show gesture definitions and perform them as human-like demos");
  gesture->require_subcommand(1);

  auto perform = std::make_shared<PerformOptions>();
  CLI::App* p = gesture->add_subcommand(
      "perform", "perform a gesture N times with human variability (minimum-jerk strokes, tremor) into a CSV");
  p->add_option("--gesture", perform->gesture, "gesture definition (assets/gestures/NAME.json)")->required();
  p->add_option("--demos", perform->demos, "number of demonstrations")->check(CLI::Range(1, 10000))->capture_default_str();
  p->add_option("--seed", perform->seed, "random seed; the same seed gives the same demos")->capture_default_str();
  p->add_option("--rate", perform->rate_Hz, "sampling rate, Hz")->check(CLI::Range(1.0, 100000.0))->capture_default_str();
  p->add_option("--variability", perform->variability, "scale every human spread (1 = careful expert, 2-3 = novice, 0 = none)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  p->add_option("--decimals", perform->decimals, "digits after the point in the CSV (6 = 1 micrometre)")
      ->check(CLI::Range(0, 17))
      ->capture_default_str();
  p->add_option("--out", perform->out, "output CSV (demo,t,x,y,z), or a folder with --folder")->required();
  p->add_flag("--folder", perform->folder, "write one CSV per demo into the folder --out");
  p->add_flag("--json", perform->json, "print a JSON summary");
  p->callback([perform] { RunPerform(*perform); });

  auto show_path = std::make_shared<std::string>();
  auto show_json = std::make_shared<bool>(false);
  CLI::App* s = gesture->add_subcommand("show", "print a gesture definition: strokes, waypoints, durations");
  s->add_option("GESTURE", *show_path, "gesture definition (JSON)")->required();
  s->add_flag("--json", *show_json, "print the validated definition as JSON");
  s->callback([show_path, show_json] { RunShow(*show_path, *show_json); });
}

}  // namespace hst::cli
