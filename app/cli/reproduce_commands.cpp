// skilltrainer-cli reproduce | score: use a learned skill (GMR reproduction, trial scores).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "app/cli/cli_support.h"
#include "app/cli/commands.h"
#include "core/csv_io.h"
#include "core/error.h"
#include "core/gmr.h"
#include "core/model_io.h"
#include "core/scoring.h"

namespace hst::cli {

namespace {

//---------------- reproduce ----------------

struct ReproduceOptions {
  std::string model;
  int steps = 0;  // 0 = the model's resample count, else 100
  std::optional<double> from, to;
  std::string covariance = "total";
  std::vector<std::string> features;  // outputs to reproduce; empty = all
  std::string out;
  bool json = false;
};

// model columns of the named outputs (all outputs when none are named)
std::vector<int> OutputColumns(const core::SkillModel& model, const std::vector<std::string>& names) {
  std::vector<int> columns;
  if (names.empty()) {
    for (int c = 1; c < model.D(); ++c) columns.push_back(c);
    return columns;
  }
  for (const std::string& name : names) {
    const auto it = std::find(model.features.begin() + 1, model.features.end(), name);
    if (it == model.features.end()) {
      std::string list;
      for (const std::string& f : model.output_names()) list += (list.empty() ? "" : ", ") + f;
      UsageError("--features", "the model has no output '" + name + "' (outputs: " + list + ")");
    }
    columns.push_back(static_cast<int>(it - model.features.begin()));
  }
  return columns;
}

void RunReproduce(const ReproduceOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const core::SkillModel model = core::LoadSkillModel(o.model);
  const int steps = o.steps > 0 ? o.steps : (model.preprocessing.resample > 0 ? model.preprocessing.resample : 100);
  const core::InputRange range = core::DefaultInputRange(model);
  const double from = o.from.value_or(range.min), to = o.to.value_or(range.max);
  if (!(from < to)) UsageError("--from", "--from must be below --to (" + Fixed(from, 6) + " >= " + Fixed(to, 6) + ")");

  core::GmrOptions options;
  options.outputs = OutputColumns(model, o.features);
  std::vector<std::string> names;
  for (const int c : options.outputs) names.push_back(model.features[c]);
  options.covariance = o.covariance == "within" ? core::GmrCovariance::kWithinComponent : core::GmrCovariance::kTotal;
  const core::GaussianMixtureRegression gmr(model.gmm, options);
  const Eigen::VectorXd inputs = Eigen::VectorXd::LinSpaced(steps, from, to);
  const core::GmrResult result = gmr.Reproduce(inputs);
  core::WriteGmrCsv(o.out, model.input_name(), names, inputs, result.means, result.covariances);
  const double seconds = SecondsSince(start);

  // the widest 2-sigma band along the way, per output: how certain the reproduction is
  Json max_sd = Json::object();
  for (int c = 0; c < gmr.output_dim(); ++c) {
    double sd = 0.0;
    for (const Eigen::MatrixXd& S : result.covariances) sd = std::max(sd, std::sqrt(S(c, c)));
    max_sd[names[c]] = sd;
  }
  if (o.json) {
    PrintJson({{"steps", steps},
               {"from", from},
               {"to", to},
               {"input", model.input_name()},
               {"outputs", names},
               {"covariance", o.covariance},
               {"out", o.out},
               {"max_sd", max_sd},
               {"seconds", seconds}});
    return;
  }
  std::printf("reproduced %d steps of %s from %s to %s (K = %d, %s covariance)\n", steps, model.input_name().c_str(),
              Short(from).c_str(), Short(to).c_str(), model.K(), o.covariance.c_str());
  for (int c = 0; c < gmr.output_dim(); ++c)
    std::printf("  %-10s start %-12s end %-12s largest sd %s\n", names[c].c_str(),
                Short(result.means(0, c)).c_str(), Short(result.means(steps - 1, c)).c_str(),
                Short(max_sd[names[c]].get<double>()).c_str());
  if (!model.input_range && !o.from)
    std::printf("note: the model stores no training input range; used the components' span\n");
  std::printf("wrote %s\n", o.out.c_str());
}

//---------------- score ----------------

struct ScoreOptions {
  std::string model;
  std::string trial;
  std::vector<std::string> features;  // the trial's columns for the model's outputs, in order
  std::string input;                  // the trial's input column
  bool json = false;
};

Json ScoreJson(const core::TrialScore& s) {
  return {{"loglik", s.loglik},
          {"loglik_mean", s.loglik_mean},
          {"n", s.n},
          {"rmse", s.rmse},
          {"dtw", s.dtw},
          {"dtw_cost", s.dtw_cost},
          {"duration", s.duration},
          {"duration_error", s.duration_error ? Json(*s.duration_error) : Json(nullptr)}};
}

void RunScore(const ScoreOptions& o) {
  const core::SkillModel model = core::LoadSkillModel(o.model);
  // the trial's columns by the model's feature names
  core::CsvReadOptions read;
  read.input_column = o.input.empty() ? model.input_name() : o.input;
  read.channels = o.features.empty() ? model.output_names() : o.features;
  if (read.channels.size() != model.output_names().size())
    UsageError("--features", "name " + std::to_string(model.output_names().size()) +
                                 " trial columns, one for each model output in order");
  std::vector<core::DemoSource> sources;
  const core::DemoSet trials = core::ReadDemoSet(o.trial, read, &sources);

  std::vector<core::TrialScore> scores;
  for (int m = 0; m < trials.demo_count(); ++m) {
    try {
      scores.push_back(core::ScoreTrial(model, trials.demos[m]));
    } catch (const core::InputError& e) {
      throw core::InputError(sources[m].file, sources[m].first_line, 0, e.what());
    }
  }
  // one trial: its score; several: totals over all of them, and each one
  core::TrialScore all;
  double squared = 0.0, dtw = 0.0, duration_error = 0.0;
  for (const core::TrialScore& s : scores) {
    all.loglik += s.loglik;
    all.n += s.n;
    squared += s.rmse * s.rmse * s.n;
    dtw += s.dtw;
    all.dtw_cost += s.dtw_cost;
    all.duration += s.duration;
    if (s.duration_error) duration_error += *s.duration_error;
  }
  const double count = static_cast<double>(scores.size());
  all.loglik_mean = all.loglik / all.n;
  all.rmse = std::sqrt(squared / all.n);
  all.dtw = dtw / count;
  all.duration /= count;
  if (scores.front().duration_error) all.duration_error = duration_error / count;

  if (o.json) {
    Json j = ScoreJson(all);
    j["trials_scored"] = scores.size();
    j["expected_loglik_mean"] = model.expected_loglik_mean ? Json(*model.expected_loglik_mean) : Json(nullptr);
    if (scores.size() > 1) {
      j["trials"] = Json::array();
      for (std::size_t m = 0; m < scores.size(); ++m) {
        Json t = ScoreJson(scores[m]);
        t["label"] = sources[m].label;
        j["trials"].push_back(t);
      }
    }
    PrintJson(j);
    return;
  }
  const auto line = [&](const std::string& label, const core::TrialScore& s) {
    std::string timing = Fixed(s.duration, 3);
    if (s.duration_error) timing += " (" + std::string(*s.duration_error >= 0 ? "+" : "") + Fixed(*s.duration_error, 3) + ")";
    std::printf("%-22s log-likelihood %-10s mean %-9s  rmse %-10s  dtw %-10s  duration %s\n", label.c_str(),
                Fixed(s.loglik, 2).c_str(), Fixed(s.loglik_mean, 3).c_str(), Short(s.rmse).c_str(),
                Short(s.dtw).c_str(), timing.c_str());
  };
  std::printf("scored %zu trial%s against %s (K = %d, %d points each after preprocessing)\n", scores.size(),
              scores.size() == 1 ? "" : "s", o.model.c_str(), model.K(), scores.front().n);
  for (std::size_t m = 0; m < scores.size(); ++m) line(sources[m].label, scores[m]);
  if (scores.size() > 1) line("all", all);
  if (model.expected_loglik_mean)
    std::printf("the teacher's demos score %s per point on average\n", Fixed(*model.expected_loglik_mean, 3).c_str());
}

}  // namespace

void RegisterReproduceCommands(CLI::App& app) {
  auto r = std::make_shared<ReproduceOptions>();
  CLI::App* reproduce = app.add_subcommand("reproduce", "Gaussian mixture regression: the expected trajectory with its covariance");
  reproduce->add_option("MODEL", r->model, "model JSON (from fit)")->required();
  reproduce->add_option("--steps", r->steps, "number of evenly spaced inputs, both ends included (default: the model's resample count, else 100)")
      ->check(CLI::Range(2, 100000000));
  reproduce->add_option("--from", r->from, "first input (default: the training input range stored in the model)");
  reproduce->add_option("--to", r->to, "last input (default: the training input range stored in the model)");
  reproduce->add_option("--covariance", r->covariance, "total (law of total covariance) or within (within-component only)")
      ->check(CLI::IsMember({"total", "within"}))
      ->capture_default_str();
  reproduce->add_option("--features", r->features, "outputs to reproduce, comma-separated (default: all the model's outputs)")
      ->delimiter(',');
  reproduce->add_option("--out", r->out, "output CSV: input, mean_<c>..., cov_<a>_<b> for a <= b")->required();
  reproduce->add_flag("--json", r->json, "print a JSON summary");
  reproduce->callback([r] { RunReproduce(*r); });

  auto s = std::make_shared<ScoreOptions>();
  CLI::App* score = app.add_subcommand("score", "score trials against a model: log-likelihood, RMS and DTW distance, timing");
  score->add_option("MODEL", s->model, "model JSON (from fit)")->required();
  score->add_option("TRIAL", s->trial, "trial CSV (or folder) with the model's feature columns; several demos are scored each")
      ->required();
  score->add_option("--features", s->features,
                    "the trial's columns for the model's outputs, in order (default: the model's feature names)")
      ->delimiter(',');
  score->add_option("--input", s->input, "the trial's input column (default: the model's input name)");
  score->add_flag("--json", s->json, "print a JSON summary");
  score->callback([s] { RunScore(*s); });
}

}  // namespace hst::cli
