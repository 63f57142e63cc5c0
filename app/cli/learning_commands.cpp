// skilltrainer-cli fit | select: learn a skill's Gaussian mixture and estimate its component count.
#include <cstdio>
#include <memory>

#include "app/cli/cli_support.h"
#include "app/cli/commands.h"
#include "core/dtw.h"
#include "core/em.h"
#include "core/error.h"
#include "core/model_io.h"
#include "core/model_selection.h"
#include "core/skill_training.h"

namespace hst::cli {

namespace {

// the options fit and select share: data, preprocessing, how K is estimated, EM settings
struct LearnOptions {
  DataOptions data;
  core::PreprocessOptions preprocessing;
  std::string align = "none";
  std::string select = "auto";
  int kmax = 0;
  double lambda = 0.01;
  std::optional<double> bic_threshold;
  std::string plane = "principal";
  int min_run = 2;
  std::string init = "kmeans";
  unsigned long long seed = 0;
  double tol = 1e-6;
  double reg = 1e-6;
  int max_iter = 100;
  int restarts = 3;
  bool json = false;
};

void AddLearnOptions(CLI::App* sub, LearnOptions* o, bool with_init) {
  AddDataOptions(sub, &o->data);
  AddPreprocessOptions(sub, &o->preprocessing);
  sub->add_option("--align", o->align, "dtw: align the demos to their medoid by dynamic time warping before fitting")
      ->check(CLI::IsMember({"none", "dtw"}))
      ->capture_default_str();
  sub->add_option("--select", o->select, "how K is estimated: auto, direction, bic, aic, caic, bic-lambda, incremental")
      ->check(CLI::IsMember({"auto", "direction", "bic", "aic", "caic", "bic-lambda", "incremental"}))
      ->capture_default_str();
  sub->add_option("--kmax", o->kmax, "largest K of the sweeps (0: automatic, max(10, 2 x the direction estimate), extended while the BIC minimum is at the end)")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  sub->add_option("--lambda", o->lambda, "penalty scale of BIC_lambda (the thesis: 0.01)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--bic-threshold", o->bic_threshold, "incremental k-means: stop as soon as BIC falls to this value");
  sub->add_option("--plane", o->plane, "direction estimate's plane: principal, xy, xz or yz")
      ->check(CLI::IsMember({"principal", "xy", "xz", "yz"}))
      ->capture_default_str();
  sub->add_option("--min-run", o->min_run, "direction estimate: shortest run of equal directions that counts, steps")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  if (with_init)
    sub->add_option("--init", o->init, "EM start: kmeans (k-means++ from --seed), tbins (equal time bins) or FILE.json (weights, means, covariances)")
        ->capture_default_str();
  else
    sub->add_option("--init", o->init, "EM start of every fit: kmeans or tbins")
        ->check(CLI::IsMember({"kmeans", "tbins"}))
        ->capture_default_str();
  sub->add_option("--seed", o->seed, "k-means seed (restart r uses seed + r)")->capture_default_str();
  sub->add_option("--tol", o->tol, "stop EM when the mean per-point log-likelihood changes less (0: run exactly --max-iter)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--reg", o->reg, "added to every covariance diagonal at each M-step")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--max-iter", o->max_iter, "EM iterations at most")->check(CLI::Range(0, 100000000))->capture_default_str();
  sub->add_option("--restarts", o->restarts, "EM fits per K from k-means seeds seed, seed+1, ...; the best is kept")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  sub->add_flag("--json", o->json, "print a JSON summary");
}

core::DirectionPlane ParsePlane(const std::string& name) {
  if (name == "xy") return core::DirectionPlane::kXY;
  if (name == "xz") return core::DirectionPlane::kXZ;
  if (name == "yz") return core::DirectionPlane::kYZ;
  return core::DirectionPlane::kPrincipal;
}

// the selection settings of the options; progress on a terminal
core::SelectionOptions SelectionSettings(const LearnOptions& o, Progress* progress) {
  core::SelectionOptions s;
  s.method = *core::ParseSelectionMethod(o.select);
  s.kmax = o.kmax;
  s.lambda = o.lambda;
  s.bic_threshold = o.bic_threshold;
  s.direction.plane = ParsePlane(o.plane);
  s.direction.min_run = o.min_run;
  s.restarts = o.restarts;
  s.em.init = o.init == "tbins" ? core::EmInit::kTimeBins : core::EmInit::kKMeans;
  s.em.seed = o.seed;
  s.em.tol = o.tol;
  s.em.reg = o.reg;
  s.em.max_iter = o.max_iter;
  s.progress = [progress](const core::SelectionProgress& p) {
    progress->Show(p.stage + " K " + std::to_string(p.done) + "/" + std::to_string(p.total));
    return true;
  };
  return s;
}

Json SelectionJson(const core::SelectionResult& r) {
  Json table = Json::array();
  for (const core::CriterionRow& row : r.sweep.table)
    table.push_back({{"K", row.K},
                     {"loglik", row.loglik},
                     {"aic", row.aic},
                     {"bic", row.bic},
                     {"caic", row.caic},
                     {"bic_lambda", row.bic_lambda},
                     {"free_parameters", row.free_parameters},
                     {"iterations", row.iterations},
                     {"converged", row.converged},
                     {"seconds", row.seconds}});
  Json chosen = Json::object();
  if (!r.sweep.table.empty()) {
    chosen["aic"] = r.sweep.chosen.aic;
    chosen["bic"] = r.sweep.chosen.bic;
    chosen["caic"] = r.sweep.chosen.caic;
    chosen["bic_lambda"] = r.sweep.chosen.bic_lambda;
  }
  if (r.direction.K > 0) chosen["direction"] = r.direction.K;
  if (r.incremental.K > 0) chosen["incremental"] = r.incremental.K;
  chosen[core::SelectionMethodName(r.method)] = r.K;
  Json steps = Json::array();
  for (const core::IncrementalStep& s : r.incremental.steps)
    steps.push_back({{"K", s.K}, {"loglik", s.loglik}, {"bic", s.bic}, {"seconds", s.seconds}});
  return {{"K", r.K},
          {"method", core::SelectionMethodName(r.method)},
          {"reason", r.reason},
          {"table", table},
          {"chosen", chosen},
          {"direction",
           {{"K", r.direction.K}, {"counts", r.direction.per_demo}, {"mean", r.direction.mean}, {"seconds", r.direction.seconds}}},
          {"incremental",
           {{"K", r.incremental.K}, {"steps", steps}, {"stop_reason", r.incremental.stop_reason}, {"seconds", r.incremental.seconds}}},
          {"notes", r.sweep.notes},
          {"seconds", r.seconds}};
}

void PrintSelection(const core::SelectionResult& r) {
  if (!r.sweep.table.empty()) {
    const auto mark = [](int k, int chosen) { return k == chosen ? "*" : " "; };
    std::printf("   K   log-likelihood           AIC           BIC          CAIC    BIC_lambda   EM iter\n");
    for (const core::CriterionRow& row : r.sweep.table)
      std::printf("%4d %16.3f %12.3f%s %12.3f%s %12.3f%s %12.3f%s %6d%s\n", row.K, row.loglik, row.aic,
                  mark(row.K, r.sweep.chosen.aic), row.bic, mark(row.K, r.sweep.chosen.bic), row.caic,
                  mark(row.K, r.sweep.chosen.caic), row.bic_lambda, mark(row.K, r.sweep.chosen.bic_lambda),
                  row.iterations, row.converged ? "" : "+");
    std::printf("(* the minimum of each criterion; + EM stopped at --max-iter)\n");
  }
  std::string counts;
  for (const int c : r.direction.per_demo) counts += (counts.empty() ? "" : " ") + std::to_string(c);
  if (r.direction.K > 0)
    std::printf("direction changes   K = %-3d (per demo: %s; mean %.2f)\n", r.direction.K, counts.c_str(), r.direction.mean);
  if (!r.sweep.table.empty()) {
    std::printf("AIC                 K = %d\n", r.sweep.chosen.aic);
    std::printf("BIC                 K = %d\n", r.sweep.chosen.bic);
    std::printf("CAIC                K = %d\n", r.sweep.chosen.caic);
    std::printf("BIC_lambda          K = %d\n", r.sweep.chosen.bic_lambda);
  }
  if (r.incremental.K > 0)
    std::printf("incremental k-means K = %-3d (%s)\n", r.incremental.K, r.incremental.stop_reason.c_str());
  std::printf("chosen (%s)%*sK = %d: %s\n", core::SelectionMethodName(r.method),
              std::max(1, 12 - static_cast<int>(std::string(core::SelectionMethodName(r.method)).size())), "", r.K,
              r.reason.c_str());
  for (const std::string& note : r.sweep.notes) std::printf("note: %s\n", note.c_str());
}

//---------------- fit ----------------

struct FitOptions {
  LearnOptions learn;
  std::string k = "auto";
  bool select_given = false;
  std::string out;
};

void RunFit(const FitOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const core::DemoSet demos = LoadDemoSet(o.learn.data);
  Progress progress("fit");

  core::SkillTrainingOptions t;
  t.preprocessing = o.learn.preprocessing;
  t.align_dtw = o.learn.align == "dtw";
  t.selection = SelectionSettings(o.learn, &progress);
  t.selection.all_strategies = false;
  t.em = t.selection.em;
  t.restarts = o.learn.restarts;
  if (o.k != "auto") {
    std::size_t used = 0;
    int k = 0;
    try {
      k = std::stoi(o.k, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != o.k.size() || k < 1) UsageError("--k", "expected a number of components >= 1 or auto, got '" + o.k + "'");
    if (o.select_given) UsageError("--select", "--select estimates K; it cannot be combined with --k " + o.k);
    t.components = k;
  }
  if (o.learn.init != "kmeans" && o.learn.init != "tbins") {
    // a start from a file: weights, means and covariances (a model file, or another tool's)
    if (o.select_given) UsageError("--select", "--init " + o.learn.init + " fixes K to the start's; --select cannot apply");
    const core::SkillModel initial = core::LoadSkillModel(o.learn.init);
    const std::vector<std::string> names = [&] {
      core::DemoSet header;
      header.input_name = demos.input_name;
      header.channels = demos.channels;
      return header.StackedNames();
    }();
    if (initial.features != names) {
      std::string a, b;
      for (const std::string& f : initial.features) a += (a.empty() ? "" : ",") + f;
      for (const std::string& f : names) b += (b.empty() ? "" : ",") + f;
      throw core::InputError(o.learn.init, 0, 0, "features (" + a + ") differ from the data's columns (" + b + ")");
    }
    t.em.init = core::EmInit::kGiven;
    t.em.initial = initial.gmm;
  }

  const core::SkillTrainingResult result = core::TrainSkill(demos, t);
  progress.Show("saving");
  core::SaveSkillModel(o.out, result.model);
  const core::SkillModel& m = result.model;
  const core::TrainingRecord& tr = *m.training;
  const double seconds = SecondsSince(start);

  if (o.learn.json) {
    Json j = {{"K", m.K()},
              {"D", m.D()},
              {"features", m.features},
              {"loglik", tr.loglik},
              {"loglik_mean", tr.loglik_mean},
              {"bic", tr.bic},
              {"iterations", tr.iterations},
              {"converged", tr.converged},
              {"n", tr.n},
              {"demos", tr.demos},
              {"seconds", seconds},
              {"em_seconds", tr.seconds},
              {"init", tr.init},
              {"preprocessing", PreprocessJson(m.preprocessing)},
              {"align", m.alignment},
              {"expected_loglik_mean", *m.expected_loglik_mean},
              {"expected_duration", *m.expected_duration},
              {"input_range", {m.input_range->min, m.input_range->max}},
              {"notes", result.notes},
              {"out", o.out}};
    j["selection"] = result.selection ? SelectionJson(*result.selection)
                                      : Json{{"K", m.K()}, {"method", m.selection->method}};
    PrintJson(j);
    return;
  }
  std::printf("data      %d demos, %d points of %s (%s)\n", tr.demos, tr.n, m.features.front().c_str(),
              [&] {
                std::string s;
                for (std::size_t i = 1; i < m.features.size(); ++i) s += (i > 1 ? ", " : "") + m.features[i];
                return s;
              }()
                  .c_str());
  std::printf("K         %d (%s%s%s)\n", m.K(), m.selection->method.c_str(), result.selection ? ": " : "",
              result.selection ? result.selection->reason.c_str() : "");
  std::printf("EM        %d iterations, %s, start %s, %.3f s\n", tr.iterations,
              tr.converged ? "converged" : "stopped at --max-iter", tr.init.c_str(), tr.seconds);
  std::printf("fit       log-likelihood %.3f (%.4f per point), BIC %.3f\n", tr.loglik, tr.loglik_mean, tr.bic);
  std::printf("expected  the demos score %.4f per point as trials; mean duration %s\n", *m.expected_loglik_mean,
              core::FormatNumber(*m.expected_duration, 3).c_str());
  for (const std::string& note : result.notes) std::printf("note: %s\n", note.c_str());
  std::printf("wrote     %s (%.3f s in all)\n", o.out.c_str(), seconds);
}

//---------------- select ----------------

void RunSelect(const LearnOptions& o) {
  const core::DemoSet raw = LoadDemoSet(o.data);
  core::DemoSet set = core::Preprocess(raw, o.preprocessing);
  if (o.align == "dtw" && set.demo_count() > 1) set = core::AlignDemos(set).aligned;
  Progress progress("select");
  core::SelectionOptions s = SelectionSettings(o, &progress);
  s.all_strategies = true;
  const core::SelectionResult r = core::SelectComponentCount(set, s);
  if (o.json) {
    Json j = SelectionJson(r);
    j["n"] = set.total_samples();
    j["D"] = 1 + set.channel_count();
    j["demos"] = set.demo_count();
    j["lambda"] = o.lambda;
    j["preprocessing"] = PreprocessJson(o.preprocessing);
    PrintJson(j);
    return;
  }
  std::printf("%d demos, %d points in %d dimensions; selection took %.3f s\n", set.demo_count(), set.total_samples(),
              1 + set.channel_count(), r.seconds);
  PrintSelection(r);
}

}  // namespace

void RegisterLearningCommands(CLI::App& app) {
  auto f = std::make_shared<FitOptions>();
  CLI::App* fit = app.add_subcommand("fit", "learn a Gaussian mixture model of demonstrations (K estimated or given)");
  AddLearnOptions(fit, &f->learn, true);
  fit->add_option("--k", f->k, "number of components, or auto (estimated by --select)")->capture_default_str();
  fit->add_option("--out", f->out, "model JSON to write")->required();
  fit->callback([f, fit] {
    f->select_given = fit->count("--select") > 0;
    RunFit(*f);
  });

  auto s = std::make_shared<LearnOptions>();
  CLI::App* select = app.add_subcommand(
      "select", "estimate the number of components with every strategy: direction changes, AIC/BIC/CAIC/BIC_lambda sweep, incremental k-means");
  AddLearnOptions(select, s.get(), false);
  select->callback([s] { RunSelect(*s); });
}

}  // namespace hst::cli
