// skilltrainer-cli study paper: the paper's whole experiment on the simulated Falcon
// (devices/paper_study.h) and a report folder that puts each of our numbers beside the paper's.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/cli/cli_support.h"
#include "app/cli/commands.h"
#include "app/cli/study_figures.h"
#include "core/atomic_file.h"
#include "core/csv_io.h"
#include "core/error.h"
#include "devices/paper_study.h"

namespace hst::cli {

namespace {

struct StudyArgs {
  std::string out;
  int training_trials = 5;
  int playback_trials = 3;
  std::uint64_t seed = 2013;
  bool figures = true;
  bool json = false;
};

// the paper's figures (Sec. IV, Tables I-II), per gesture
struct PaperFigures {
  double direction_K, direction_s, direction_bic, incremental_K, incremental_s, incremental_bic;
  double falcon_loglik;
  double training_difference, playback_difference;
};
constexpr PaperFigures kPaper[2] = {{7, 0.44, 250.08, 7.6, 0.50, 271.38, -8.69, 0.57, 0.57},
                                    {6, 0.27, 215.27, 6, 0.27, 215.31, -5.6, 0.85, 0.57}};

double MeanOf(const std::vector<dev::SelectionRun>& runs, const std::string& method, double dev::SelectionRun::*field) {
  double sum = 0.0;
  int n = 0;
  for (const auto& r : runs)
    if (r.method == method) sum += r.*field, ++n;
  return n ? sum / n : 0.0;
}
double MeanK(const std::vector<dev::SelectionRun>& runs, const std::string& method) {
  double sum = 0.0;
  int n = 0;
  for (const auto& r : runs)
    if (r.method == method) sum += r.K, ++n;
  return n ? sum / n : 0.0;
}

std::string Percent(double fraction) { return (fraction >= 0 ? "+" : "") + Fixed(100 * fraction, 1) + " %"; }

// the figures of a gesture that were written, each with its caption
std::string FiguresMarkdown(const WrittenFigures& figures, std::size_t gesture) {
  std::string md;
  for (const StudyFigure& f : figures.written)
    if (f.gesture == gesture) md += "![" + f.caption + "](" + f.file + ")\n\n*" + f.caption + "*\n\n";
  return md;
}

std::string SummaryMarkdown(const dev::PaperStudy& study, const StudyArgs& a, const WrittenFigures& figures) {
  std::string md = "# The paper's experiment on the simulated Falcon\n\n";
  md += "Tonggoed & Charoenseang, \"Human Skill Transfer System via Novint Falcon\" (AIM 2013), Sec. IV, reproduced by "
        "`skilltrainer-cli study paper` (seed " + std::to_string(a.seed) + ", " + std::to_string(a.training_trials) +
        " guided and " + std::to_string(a.playback_trials) + " unguided trials per novice and condition) in " +
        Fixed(study.seconds, 1) + " s.\n\n";
  md += "Units: positions in metres and time as the step index 1..40 (the paper's settings: 40 samples, smoothing 4). "
        "Log-likelihoods are per point and depend on these units; the paper's are in its own (unstated) units, so "
        "compare signs, orders and relative differences, not absolute values. The novices are the scripted model of "
        "devices/novice_hand.h, not people.\n\n";
  if (!figures.error.empty()) md += "**Figures missing:** " + figures.error + "\n\n";
  for (std::size_t gi = 0; gi < study.gestures.size(); ++gi) {
    const dev::GestureStudy& g = study.gestures[gi];
    const PaperFigures& p = kPaper[gi < 2 ? gi : 1];
    md += "## Gesture " + std::to_string(gi + 1) + ": " + g.gesture + "\n\n";
    md += "| Table " + std::string(gi == 0 ? "I" : "II") + " (mean of runs) | ours | paper |\n| --- | --- | --- |\n";
    md += "| direction-change K | " + Fixed(MeanK(g.runs, "direction"), 1) + " | " + Fixed(p.direction_K, 1) + " |\n";
    md += "| direction-change modelling time, s | " + Fixed(MeanOf(g.runs, "direction", &dev::SelectionRun::seconds), 4) +
          " | " + Fixed(p.direction_s, 2) + " |\n";
    md += "| direction-change BIC | " + Fixed(MeanOf(g.runs, "direction", &dev::SelectionRun::bic), 2) + " | " +
          Fixed(p.direction_bic, 2) + " |\n";
    md += "| incremental k-means K (BIC stop at the direction mean) | " + Fixed(MeanK(g.runs, "incremental"), 1) + " | " +
          Fixed(p.incremental_K, 1) + " |\n";
    md += "| incremental modelling time, s | " + Fixed(MeanOf(g.runs, "incremental", &dev::SelectionRun::seconds), 4) +
          " | " + Fixed(p.incremental_s, 2) + " |\n";
    md += "| incremental BIC | " + Fixed(MeanOf(g.runs, "incremental", &dev::SelectionRun::bic), 2) + " | " +
          Fixed(p.incremental_bic, 2) + " |\n\n";
    md += "| Sec. IV.A-B | ours | paper |\n| --- | --- | --- |\n";
    md += "| recording (mean demo duration), s | " + Fixed(g.recording_seconds, 2) + " | 4.78 |\n";
    md += "| GMR reproduction, 40 steps, ms | " + Fixed(g.reproduction_ms, 4) + " | 3.6 |\n";
    md += "| Falcon alone along the reproduction: mean log-likelihood (default gains) | " + Fixed(g.falcon_loglik_mean, 2) +
          " | " + Fixed(p.falcon_loglik, 2) + " |\n";
    md += "| ... with the paper's gains (read per cm) | " + Fixed(g.falcon_paper_gains_loglik_mean, 2) + " | |\n";
    md += "| the teacher's own demos (expected likelihood) | " + Fixed(g.model.expected_loglik_mean.value_or(0), 2) + " | |\n";
    md += "| Falcon tracking error (RMS), mm | " + Fixed(1e3 * g.falcon_rms_error_m, 3) + " | |\n\n";
    md += "| Sec. IV.C, Fig. " + std::to_string(11 + gi) + " | eyes open | eyes closed | open vs closed | paper |\n";
    md += "| --- | --- | --- | --- | --- |\n";
    md += "| training phase, mean log-likelihood | " + Fixed(g.training_open, 2) + " | " + Fixed(g.training_closed, 2) +
          " | " + Percent(g.training_difference) + " | " + Percent(p.training_difference) + " |\n";
    md += "| playback phase, mean log-likelihood | " + Fixed(g.playback_open, 2) + " | " + Fixed(g.playback_closed, 2) +
          " | " + Percent(g.playback_difference) + " | " + Percent(p.playback_difference) + " |\n";
    md += "| unguided attempt before any practice | " + Fixed(g.before_practice_mean, 2) + " | | | |\n\n";
    md += "| novice | profile | condition | before practice | training | playback | playback RMS, mm |\n";
    md += "| --- | --- | --- | --- | --- | --- | --- |\n";
    for (const auto& n : g.novices)
      md += "| " + std::to_string(n.novice) + " | " + n.profile + " | " + core::SessionConditionName(n.condition) + " | " +
            Fixed(n.before_practice, 2) + " | " + Fixed(n.training_mean, 2) + " | " + Fixed(n.playback_mean, 2) + " | " +
            Fixed(1e3 * n.playback_rmse_m, 2) + " |\n";
    md += "\n";
    md += FiguresMarkdown(figures, gi);
  }
  md += "Relative difference = (eyes-open mean - eyes-closed mean) / |eyes-closed mean| of the per-point "
        "log-likelihoods (positive: eyes-open better), as the paper reports it.\n";
  return md;
}

void RunStudy(const StudyArgs& a) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec) throw core::InputError(a.out + ": cannot create the folder: " + ec.message());
  dev::PaperStudyOptions o;
  o.assets_dir = HST_ASSETS_DIR;
  o.workspace = (fs::path(a.out) / "workspace").string();
  o.training_trials = a.training_trials;
  o.playback_trials = a.playback_trials;
  o.seed = a.seed;
  const auto start = std::chrono::steady_clock::now();
  o.progress = [&](const std::string& line) {
    std::fprintf(stderr, "[%5.1f s] %s\n", SecondsSince(start), line.c_str());
    std::fflush(stderr);
  };
  const dev::PaperStudy study = dev::RunPaperStudy(o);

  // tables as CSV
  std::string runs = "gesture,run,method,K,seconds,bic\n";
  std::string novices = "gesture,novice,profile,condition,phase,trial,loglik_mean\n";
  Json gestures = Json::array();
  for (std::size_t gi = 0; gi < study.gestures.size(); ++gi) {
    const dev::GestureStudy& g = study.gestures[gi];
    for (const auto& r : g.runs)
      runs += g.gesture + "," + std::to_string(r.run) + "," + r.method + "," + std::to_string(r.K) + "," +
              core::FormatNumber(r.seconds) + "," + core::FormatNumber(r.bic) + "\n";
    Json nj = Json::array();
    for (const auto& n : g.novices) {
      const std::string head = g.gesture + "," + std::to_string(n.novice) + "," + n.profile + "," +
                               core::SessionConditionName(n.condition) + ",";
      novices += head + "before-practice,1," + core::FormatNumber(n.before_practice) + "\n";
      for (std::size_t t = 0; t < n.training.size(); ++t)
        novices += head + "training," + std::to_string(t + 1) + "," + core::FormatNumber(n.training[t]) + "\n";
      for (std::size_t t = 0; t < n.playback.size(); ++t)
        novices += head + "playback," + std::to_string(t + 1) + "," + core::FormatNumber(n.playback[t]) + "\n";
      nj.push_back({{"novice", n.novice},
                    {"profile", n.profile},
                    {"condition", core::SessionConditionName(n.condition)},
                    {"before_practice", n.before_practice},
                    {"training", n.training},
                    {"playback", n.playback},
                    {"training_mean", n.training_mean},
                    {"playback_mean", n.playback_mean}});
    }
    gestures.push_back({{"gesture", g.gesture},
                        {"K", g.model.K()},
                        {"direction_K_mean", MeanK(g.runs, "direction")},
                        {"incremental_K_mean", MeanK(g.runs, "incremental")},
                        {"bic_threshold", g.bic_threshold},
                        {"recording_seconds", g.recording_seconds},
                        {"reproduction_ms", g.reproduction_ms},
                        {"expected_loglik_mean", g.model.expected_loglik_mean.value_or(0)},
                        {"falcon_loglik_mean", g.falcon_loglik_mean},
                        {"falcon_paper_gains_loglik_mean", g.falcon_paper_gains_loglik_mean},
                        {"falcon_rms_error_m", g.falcon_rms_error_m},
                        {"before_practice_mean", g.before_practice_mean},
                        {"training_open", g.training_open},
                        {"training_closed", g.training_closed},
                        {"training_difference", g.training_difference},
                        {"playback_open", g.playback_open},
                        {"playback_closed", g.playback_closed},
                        {"playback_difference", g.playback_difference},
                        {"novices", nj}});
  }
  const fs::path out(a.out);
  core::WriteFileAtomic((out / "selection_runs.csv").string(), runs);
  core::WriteFileAtomic((out / "novices.csv").string(), novices);
  // the tables are safe on disk before the figures are tried: a machine without OSMesa keeps them
  WrittenFigures figures;
  if (a.figures) {
    o.progress("rendering the figures");
    figures = WriteStudyFigures(StudyFigures(study), a.out);
  }
  Json figure_files = Json::array();
  for (const StudyFigure& f : figures.written) figure_files.push_back(f.file);
  const std::string md = SummaryMarkdown(study, a, figures);
  core::WriteFileAtomic((out / "summary.md").string(), md);
  const Json all = {{"out", a.out}, {"seconds", study.seconds}, {"figures", figure_files}, {"gestures", gestures}};
  core::WriteFileAtomic((out / "study.json").string(), all.dump(1) + "\n");
  if (a.json) {
    PrintJson(all);
  } else {
    std::fputs(md.c_str(), stdout);
    std::printf("\nwrote %s/{summary.md, selection_runs.csv, novices.csv, study.json}, %zu figures and the sessions in %s\n",
                a.out.c_str(), figures.written.size(), o.workspace.c_str());
  }
  if (!figures.error.empty())
    throw std::runtime_error("the figures were not all written (" + figures.error +
                             "); the tables and summary.md are complete. --no-figures skips them.");
}

}  // namespace

void RegisterStudyCommands(CLI::App& app) {
  CLI::App* study = app.add_subcommand("study", "reproduce a source document's experiment end to end");
  study->require_subcommand(1);
  auto a = std::make_shared<StudyArgs>();
  CLI::App* paper = study->add_subcommand(
      "paper", "the AIM 2013 paper's Sec. IV on the simulated Falcon: Tables I-II, Fig. 10, seven novices eyes open/closed");
  paper->add_option("--out", a->out, "report folder (summary.md, CSV tables, PNG figures, study.json, the sessions)")->required();
  paper->add_option("--training-trials", a->training_trials, "guided trials per novice and condition")
      ->check(CLI::Range(1, 50))
      ->capture_default_str();
  paper->add_option("--playback-trials", a->playback_trials, "unguided trials after training")
      ->check(CLI::Range(1, 50))
      ->capture_default_str();
  paper->add_option("--seed", a->seed, "the expert's and novices' seed")->capture_default_str();
  paper->add_flag("!--no-figures", a->figures, "write no PNG figures (for machines without OSMesa)");
  paper->add_flag("--json", a->json, "print one JSON object (progress goes to stderr)");
  paper->callback([a] { RunStudy(*a); });
}

}  // namespace hst::cli
