// skilltrainer-cli demo: a headless end-to-end run of the learner on the bundled example skills
// (what scripts/run shows until the window app exists).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/cli/cli_support.h"
#include "app/cli/commands.h"
#include "core/error.h"
#include "core/gesture.h"
#include "core/gmr.h"
#include "core/model_io.h"
#include "core/scoring.h"
#include "core/skill_training.h"

namespace hst::cli {

namespace {

namespace fs = std::filesystem;

struct DemoOptions {
  std::string assets = HST_ASSETS_DIR;
  std::vector<std::string> features;
  std::string out;
  bool json = false;
};

// the paper's preprocessing: 40 samples per demo, moving average over 4, the step index as input
core::PreprocessOptions PaperPreprocessing() {
  core::PreprocessOptions p;
  p.resample = 40;
  p.smooth = 4;
  p.time = core::TimeNormalisation::kStep;
  return p;
}

// a trial that is demo 1 moved 5 mm to the right and performed 25 % slower
core::Demonstration Perturbed(const core::DemoSet& set) {
  core::Demonstration d = set.demos.front();
  d.input = d.input(0) + 1.25 * (d.input.array() - d.input(0));
  const int y = set.ChannelIndex("y");
  d.values.col(y >= 0 ? y : 0).array() += 0.005;
  return d;
}

// a small text plot of trajectories in the plane of two channels: demos '.', reproduction '#'
std::vector<std::string> Sketch(const core::DemoSet& demos, const Eigen::MatrixXd& reproduction, int a, int b) {
  const int width = 56, height = 16;
  double lo_a = INFINITY, hi_a = -INFINITY, lo_b = INFINITY, hi_b = -INFINITY;
  for (const core::Demonstration& d : demos.demos) {
    lo_a = std::min(lo_a, d.values.col(a).minCoeff());
    hi_a = std::max(hi_a, d.values.col(a).maxCoeff());
    lo_b = std::min(lo_b, d.values.col(b).minCoeff());
    hi_b = std::max(hi_b, d.values.col(b).maxCoeff());
  }
  std::vector<std::string> rows(height, std::string(width, ' '));
  const auto put = [&](double va, double vb, char c) {
    const int col = static_cast<int>(std::lround((va - lo_a) / (hi_a - lo_a + 1e-12) * (width - 1)));
    const int row = static_cast<int>(std::lround((hi_b - vb) / (hi_b - lo_b + 1e-12) * (height - 1)));
    if (col >= 0 && col < width && row >= 0 && row < height && (c == '#' || rows[row][col] == ' ')) rows[row][col] = c;
  };
  for (const core::Demonstration& d : demos.demos)
    for (int i = 0; i < d.samples(); ++i) put(d.values(i, a), d.values(i, b), '.');
  for (int i = 0; i < reproduction.rows(); ++i) put(reproduction(i, a), reproduction(i, b), '#');
  return rows;
}

Json ScoreJson(const core::TrialScore& s) {
  return {{"loglik", s.loglik},         {"loglik_mean", s.loglik_mean}, {"n", s.n},
          {"rmse", s.rmse},             {"dtw", s.dtw},                 {"duration", s.duration},
          {"duration_error", s.duration_error ? Json(*s.duration_error) : Json(nullptr)}};
}

std::string ScoreLine(const std::string& label, const core::TrialScore& s) {
  char line[256];
  std::snprintf(line, sizeof line, "    %-34s %9.3f %9.2f mm %8.2f mm %+8.2f s", label.c_str(), s.loglik_mean,
                1000.0 * s.rmse, 1000.0 * s.dtw, s.duration_error.value_or(0.0));
  return line;
}

Json RunSkill(const std::string& name, const fs::path& csv, const DemoOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  DataOptions data;
  data.path = csv.string();
  data.features = o.features;
  const core::DemoSet demos = LoadDemoSet(data);
  int shortest = demos.demos.front().samples(), longest = shortest;
  for (const core::Demonstration& d : demos.demos) {
    shortest = std::min(shortest, d.samples());
    longest = std::max(longest, d.samples());
  }
  if (!o.json)
    std::printf("\n== %s: %d demos of %d-%d samples, channels %s\n", name.c_str(), demos.demo_count(), shortest, longest,
                [&] {
                  std::string s;
                  for (const std::string& c : demos.channels) s += (s.empty() ? "" : ",") + c;
                  return s;
                }()
                    .c_str());

  // learn: every strategy estimates K, auto decides, EM fits
  Progress progress(name);
  core::SkillTrainingOptions t;
  t.preprocessing = PaperPreprocessing();
  t.selection.method = core::SelectionMethod::kAuto;
  t.selection.all_strategies = true;
  t.selection.progress = [&](const core::SelectionProgress& p) {
    progress.Show(p.stage + " K " + std::to_string(p.done) + "/" + std::to_string(p.total));
    return true;
  };
  const core::SkillTrainingResult r = core::TrainSkill(demos, t);
  const core::SelectionResult& sel = *r.selection;
  const core::SkillModel& model = r.model;

  // reproduce the paper's 40 steps
  const Eigen::MatrixXd reproduction = core::ReproduceMean(model, 40).rightCols(model.D() - 1);
  const core::GaussianMixtureRegression gmr(model.gmm);
  const core::GmrResult band = gmr.Reproduce(Eigen::VectorXd::LinSpaced(40, 1.0, 40.0));
  double widest_sd = 0.0;
  for (const Eigen::MatrixXd& S : band.covariances) widest_sd = std::max(widest_sd, std::sqrt(S.diagonal().maxCoeff()));

  // score: the demos, a perturbed copy of demo 1, and a novice performing the gesture
  const core::TrialScore perturbed = core::ScoreTrial(model, Perturbed(demos));
  std::optional<core::TrialScore> novice;
  const fs::path gesture_file = fs::path(o.assets) / "gestures" / (name + ".json");
  if (fs::exists(gesture_file) && demos.channels == std::vector<std::string>{"x", "y", "z"}) {
    const core::Gesture gesture = core::LoadGesture(gesture_file.string());
    const core::Performance p = core::Perform(gesture, core::HumanVariability().Scaled(3.0), 7, 100.0);
    novice = core::ScoreTrial(model, core::Demonstration{p.t_s, p.p_m});
  }
  const double seconds = SecondsSince(start);

  if (!o.out.empty()) {
    const fs::path folder = fs::path(o.out) / name;
    fs::create_directories(folder);
    core::SaveSkillModel((folder / "model.json").string(), model);
    core::WriteGmrCsv((folder / "reproduction.csv").string(), model.input_name(), model.output_names(),
                      Eigen::VectorXd::LinSpaced(40, 1.0, 40.0), band.means, band.covariances);
  }

  Json chosen = Json::object();
  chosen["direction"] = sel.direction.K;
  chosen["aic"] = sel.sweep.chosen.aic;
  chosen["bic"] = sel.sweep.chosen.bic;
  chosen["caic"] = sel.sweep.chosen.caic;
  chosen["bic_lambda"] = sel.sweep.chosen.bic_lambda;
  chosen["incremental"] = sel.incremental.K;
  chosen["auto"] = sel.K;
  Json demo_scores = Json::array();
  for (const core::TrialScore& s : r.demo_scores) demo_scores.push_back(ScoreJson(s));
  Json out = {{"name", name},
              {"demos", demos.demo_count()},
              {"K", model.K()},
              {"chosen", chosen},
              {"direction_counts", sel.direction.per_demo},
              {"reason", sel.reason},
              {"selection_seconds", sel.seconds},
              {"loglik", model.training->loglik},
              {"loglik_mean", model.training->loglik_mean},
              {"bic", model.training->bic},
              {"iterations", model.training->iterations},
              {"expected_loglik_mean", *model.expected_loglik_mean},
              {"reproduction_max_sd", widest_sd},
              {"scores", {{"demos", demo_scores}, {"perturbed", ScoreJson(perturbed)}}},
              {"seconds", seconds}};
  if (novice) out["scores"]["novice"] = ScoreJson(*novice);
  if (o.json) return out;

  // the readable summary
  std::printf("  preprocessing: resample T = 40, moving average W = 4, input = step 1..40 (the paper's)\n");
  std::printf("  estimating K (%d demos x 40 points, D = %d):\n", demos.demo_count(), model.D());
  std::string counts;
  for (const int c : sel.direction.per_demo) counts += (counts.empty() ? "" : " ") + std::to_string(c);
  std::printf("    direction changes     K = %-3d per demo %s   %7.1f ms\n", sel.direction.K, counts.c_str(),
              1000.0 * sel.direction.seconds);
  std::printf("    AIC / BIC / CAIC      K = %d / %d / %d   sweep K = 1..%d %7.1f ms\n", sel.sweep.chosen.aic,
              sel.sweep.chosen.bic, sel.sweep.chosen.caic, sel.sweep.table.empty() ? 0 : sel.sweep.table.back().K,
              1000.0 * sel.sweep.seconds);
  std::printf("    BIC_lambda (0.01)     K = %d\n", sel.sweep.chosen.bic_lambda);
  std::printf("    incremental k-means   K = %-3d %s %7.1f ms\n", sel.incremental.K, sel.incremental.stop_reason.c_str(),
              1000.0 * sel.incremental.seconds);
  std::printf("    auto                  K = %d: %s\n", sel.K, sel.reason.c_str());
  std::printf("  fit: K = %d, %d EM iterations (%s), log-likelihood %.2f (%.3f per point), BIC %.2f\n", model.K(),
              model.training->iterations, model.training->converged ? "converged" : "max-iter", model.training->loglik,
              model.training->loglik_mean, model.training->bic);
  std::printf("  reproduce: GMR over steps 1..40, widest standard deviation %.2f mm\n", 1000.0 * widest_sd);
  // sketch in the plane of the two channels that vary most
  Eigen::VectorXd spread(model.D() - 1);
  for (int c = 0; c < model.D() - 1; ++c) spread(c) = reproduction.col(c).maxCoeff() - reproduction.col(c).minCoeff();
  std::vector<int> order(static_cast<std::size_t>(model.D() - 1));
  for (int c = 0; c < model.D() - 1; ++c) order[static_cast<std::size_t>(c)] = c;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return spread(a) > spread(b); });
  if (order.size() >= 2) {
    const int a = std::min(order[0], order[1]), b = std::max(order[0], order[1]);
    std::printf("  %s (right) against %s (up): demos '.', GMR mean '#'\n", demos.channels[a].c_str(),
                demos.channels[b].c_str());
    for (const std::string& row : Sketch(r.prepared, reproduction, a, b)) std::printf("    |%s|\n", row.c_str());
  }
  std::printf("  scores (the paper's mean log-likelihood per point; distances to the GMR mean):\n");
  std::printf("    %-34s %9s %12s %11s %10s\n", "trial", "loglik", "rmse", "dtw", "timing");
  for (int m = 0; m < demos.demo_count(); ++m) std::printf("%s\n", ScoreLine("demo " + std::to_string(m + 1), r.demo_scores[m]).c_str());
  std::printf("%s\n", ScoreLine("demo 1, 5 mm right and 25% slower", perturbed).c_str());
  if (novice) std::printf("%s\n", ScoreLine("a novice (3x the variability)", *novice).c_str());
  std::printf("    the teacher's expected score: %.3f per point\n", *model.expected_loglik_mean);
  if (!o.out.empty()) std::printf("  wrote %s/%s/model.json and reproduction.csv\n", o.out.c_str(), name.c_str());
  return out;
}

void RunDemo(const DemoOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path skills = fs::path(o.assets) / "skills";
  std::vector<std::pair<std::string, fs::path>> found;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(skills, ec)) {
    if (!e.is_directory()) continue;
    if (fs::exists(e.path() / "demos.csv")) found.emplace_back(e.path().filename().string(), e.path() / "demos.csv");
    else if (fs::is_directory(e.path() / "demos")) found.emplace_back(e.path().filename().string(), e.path() / "demos");
  }
  if (ec) throw core::InputError(skills.string(), 0, 0, "cannot list the example skills: " + ec.message());
  if (found.empty()) throw core::InputError(skills.string(), 0, 0, "no skills found (expected <skill>/demos.csv)");
  std::sort(found.begin(), found.end());

  if (!o.json)
    std::printf("Haptic Skill Trainer: the learner on the %zu bundled example skills (headless; the window app replaces this)\n",
                found.size());
  Json skills_json = Json::array();
  for (const auto& [name, path] : found) skills_json.push_back(RunSkill(name, path, o));
  const double seconds = SecondsSince(start);
  if (o.json) {
    PrintJson({{"skills", skills_json}, {"seconds", seconds}});
    return;
  }
  std::printf("\ndone in %.2f s. Next: skilltrainer-cli fit|select|reproduce|score --help\n", seconds);
}

}  // namespace

void RegisterDemoCommand(CLI::App& app) {
  auto o = std::make_shared<DemoOptions>();
  CLI::App* demo = app.add_subcommand(
      "demo", "end-to-end on the example skills: preprocess (T=40, W=4), estimate K every way, fit, reproduce, score");
  demo->add_option("--assets", o->assets, "the assets folder (skills/<name>/demos.csv, gestures/<name>.json)")
      ->capture_default_str();
  demo->add_option("--features", o->features, "channels to learn, comma-separated (default: all)")->delimiter(',');
  demo->add_option("--out", o->out, "also write <out>/<skill>/model.json and reproduction.csv");
  demo->add_flag("--json", o->json, "print a JSON summary");
  demo->callback([o] { RunDemo(*o); });
}

}  // namespace hst::cli
