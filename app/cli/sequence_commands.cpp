// skilltrainer-cli align | hmm | gmra: the time-series learners (DTW alignment, HMM, GMRa).
#include <algorithm>
#include <cstdio>
#include <memory>

#include "app/cli/cli_support.h"
#include "app/cli/commands.h"
#include "core/csv_io.h"
#include "core/error.h"
#include "core/direction_change.h"
#include "core/dtw.h"
#include "core/gmra.h"
#include "core/hmm.h"
#include "core/hmm_io.h"
#include "core/model_io.h"
#include "core/preprocess.h"

namespace hst::cli {

namespace {

//---------------- align ----------------

struct AlignCliOptions {
  DataOptions data;
  core::PreprocessOptions preprocessing;
  std::string reference = "medoid";
  int band = -1;
  std::string out;
  bool json = false;
};

void RunAlign(const AlignCliOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const core::DemoSet raw = LoadDemoSet(o.data);
  const core::DemoSet set = core::Preprocess(raw, o.preprocessing);
  core::AlignOptions options;
  options.dtw.band = o.band;
  if (o.reference != "medoid") {
    int index = 0;
    try {
      std::size_t used = 0;
      index = std::stoi(o.reference, &used);
      if (used != o.reference.size()) throw std::invalid_argument(o.reference);
    } catch (const std::exception&) {
      UsageError("--reference", "expected medoid or a demo number 1.." + std::to_string(set.demo_count()) + ", got '" +
                                    o.reference + "'");
    }
    if (index < 1 || index > set.demo_count())
      UsageError("--reference", "demo " + o.reference + " does not exist (1.." + std::to_string(set.demo_count()) + ")");
    options.reference = index - 1;
  }
  Progress progress("align");
  progress.Show("DTW of " + std::to_string(set.demo_count()) + " demos");
  const core::Alignment alignment = core::AlignDemos(set, options);
  core::WriteDemoSetCsv(o.out, alignment.aligned);
  const double seconds = SecondsSince(start);

  if (o.json) {
    Json j = {{"reference", alignment.reference + 1},
              {"reference_method", o.reference == "medoid" ? "medoid" : "index"},
              {"costs", alignment.costs},
              {"samples", alignment.aligned.demos[alignment.reference].samples()},
              {"preprocessing", PreprocessJson(o.preprocessing)},
              {"out", o.out},
              {"seconds", seconds}};
    if (!alignment.total_costs.empty()) j["total_costs"] = alignment.total_costs;
    PrintJson(j);
    return;
  }
  std::printf("aligned %d demos to demo %d (%s) on its %d samples in %.3f s\n", set.demo_count(), alignment.reference + 1,
              o.reference == "medoid" ? "the medoid" : "chosen", alignment.aligned.demos[alignment.reference].samples(),
              seconds);
  for (int m = 0; m < set.demo_count(); ++m)
    std::printf("  demo %d: DTW cost %s%s\n", m + 1, Short(alignment.costs[m]).c_str(),
                m == alignment.reference ? "  (reference)" : "");
  std::printf("wrote %s\n", o.out.c_str());
}

//---------------- hmm ----------------

struct HmmCliOptions {
  DataOptions data;
  core::PreprocessOptions preprocessing;
  int k = 0;
  std::string topology = "left-right";
  int max_jump = 1;
  double reg = 1e-6;
  double tol = 1e-6;
  int max_iter = 100;
  std::string out;
  bool json = false;
};

void RunHmm(const HmmCliOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const core::DemoSet set = core::Preprocess(LoadDemoSet(o.data), o.preprocessing);
  // the HMM models [input, channels...], so that GMRa can condition on the input
  const std::vector<Eigen::MatrixXd> sequences = core::DemoMatrices(set);

  core::HmmOptions options;
  options.states = o.k;
  options.topology = o.topology == "ergodic" ? core::HmmTopology::kErgodic : core::HmmTopology::kLeftRight;
  options.max_jump = o.max_jump;
  options.reg = o.reg;
  options.tol = o.tol;
  options.max_iter = o.max_iter;
  Progress progress("hmm");
  options.progress = [&](int iteration, double loglik) {
    progress.Show("Baum-Welch iteration " + std::to_string(iteration) + "/" + std::to_string(o.max_iter) +
                  ", log-likelihood " + Fixed(loglik, 3));
  };
  const core::HmmFit fit = core::FitHmm(sequences, options);
  const double seconds = SecondsSince(start);

  core::HmmSkillModel model;
  model.features = set.StackedNames();
  model.hmm = fit.model;
  model.topology = o.topology;
  model.max_jump = o.max_jump;
  model.preprocessing = o.preprocessing;
  model.training = core::HmmTrainingRecord{fit.loglik,    fit.loglik_mean,       fit.iterations, fit.converged,
                                           seconds,       set.total_samples(),   set.demo_count(), o.tol,
                                           o.reg,         o.max_iter};
  const Eigen::MatrixXd all = set.Stacked();
  model.input_range = core::InputRange{all.col(0).minCoeff(), all.col(0).maxCoeff()};
  core::SaveHmmSkillModel(o.out, model);

  if (o.json) {
    PrintJson({{"K", o.k},
               {"D", model.D()},
               {"topology", o.topology},
               {"loglik", fit.loglik},
               {"loglik_mean", fit.loglik_mean},
               {"iterations", fit.iterations},
               {"converged", fit.converged},
               {"n", set.total_samples()},
               {"demos", set.demo_count()},
               {"preprocessing", PreprocessJson(o.preprocessing)},
               {"seconds", seconds},
               {"out", o.out}});
    return;
  }
  std::printf("HMM: %d %s states over %d features (%d demos, %d samples)\n", o.k, o.topology.c_str(), model.D(),
              set.demo_count(), set.total_samples());
  std::printf("Baum-Welch: %d iterations, %s, log-likelihood %s (%s per sample), %.3f s\n", fit.iterations,
              fit.converged ? "converged" : "stopped at --max-iter", Fixed(fit.loglik, 3).c_str(),
              Fixed(fit.loglik_mean, 4).c_str(), seconds);
  std::printf("wrote %s\n", o.out.c_str());
}

//---------------- gmra ----------------

struct GmraOptions {
  std::string hmm;
  std::string input_file;
  std::string input;                  // the input column in INPUT.csv; default the HMM's input name
  std::vector<std::string> features;  // outputs to produce; empty = all
  std::string covariance = "total";
  std::string out;
  bool json = false;
};

void RunGmra(const GmraOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const core::HmmSkillModel model = core::LoadHmmSkillModel(o.hmm);
  core::CsvReadOptions read;
  read.input_column = o.input.empty() ? model.input_name() : o.input;
  read.input_only = true;
  std::vector<core::DemoSource> sources;
  const core::DemoSet queries = core::ReadDemoSet(o.input_file, read, &sources);

  // outputs by name, in the HMM's feature order
  core::GmrOptions options;
  options.inputs = {0};
  std::vector<std::string> names;
  for (int c = 1; c < model.D(); ++c)
    if (o.features.empty() || std::find(o.features.begin(), o.features.end(), model.features[c]) != o.features.end()) {
      options.outputs.push_back(c);
      names.push_back(model.features[c]);
    }
  for (const std::string& f : o.features)
    if (std::find(names.begin(), names.end(), f) == names.end())
      UsageError("--features", "the HMM has no output '" + f + "'");
  options.covariance = o.covariance == "within" ? core::GmrCovariance::kWithinComponent : core::GmrCovariance::kTotal;

  // each input sequence on its own: the forward variable restarts with every sequence
  const std::vector<std::string> header = core::GmrCsvHeader(model.input_name(), names);
  const bool several = queries.demo_count() > 1;
  Eigen::MatrixXd rows(queries.total_samples(), static_cast<Eigen::Index>(header.size()) + (several ? 1 : 0));
  int row = 0;
  for (int m = 0; m < queries.demo_count(); ++m) {
    const core::Demonstration& q = queries.demos[m];
    const core::GmrResult r = core::Gmra(model.hmm, q.input, options);
    for (int i = 0; i < q.samples(); ++i, ++row) {
      int c = 0;
      if (several) rows(row, c++) = m + 1;
      rows(row, c++) = q.input(i);
      for (Eigen::Index k = 0; k < r.means.cols(); ++k) rows(row, c++) = r.means(i, k);
      for (Eigen::Index a = 0; a < r.means.cols(); ++a)
        for (Eigen::Index b = a; b < r.means.cols(); ++b) rows(row, c++) = r.covariances[i](a, b);
    }
  }
  std::vector<std::string> columns = header;
  if (several) columns.insert(columns.begin(), "demo");
  core::WriteCsvTable(o.out, columns, rows);
  const double seconds = SecondsSince(start);

  if (o.json) {
    PrintJson({{"rows", queries.total_samples()},
               {"sequences", queries.demo_count()},
               {"K", model.K()},
               {"input", model.input_name()},
               {"outputs", names},
               {"covariance", o.covariance},
               {"out", o.out},
               {"seconds", seconds}});
    return;
  }
  std::printf("GMRa: %d input sequence%s, %d rows, %d states, outputs %s\n", queries.demo_count(), several ? "s" : "",
              queries.total_samples(), model.K(), [&] {
                std::string s;
                for (const std::string& n : names) s += (s.empty() ? "" : ",") + n;
                return s;
              }()
                                                     .c_str());
  std::printf("wrote %s\n", o.out.c_str());
}

}  // namespace

void RegisterSequenceCommands(CLI::App& app) {
  auto a = std::make_shared<AlignCliOptions>();
  CLI::App* align = app.add_subcommand("align", "dynamic time warping: align every demo to a reference demo's time base");
  AddDataOptions(align, &a->data);
  AddPreprocessOptions(align, &a->preprocessing);
  align->add_option("--reference", a->reference, "medoid (least total DTW cost to the others) or a demo number 1..M")
      ->capture_default_str();
  align->add_option("--band", a->band, "Sakoe-Chiba band half-width in samples (default: none)");
  align->add_option("--out", a->out, "aligned demos as CSV (demo, input, channels)")->required();
  align->add_flag("--json", a->json, "print a JSON summary");
  align->callback([a] { RunAlign(*a); });

  auto h = std::make_shared<HmmCliOptions>();
  CLI::App* hmm = app.add_subcommand("hmm", "fit a hidden Markov model (Gaussian emissions, Baum-Welch) for GMRa");
  AddDataOptions(hmm, &h->data);
  AddPreprocessOptions(hmm, &h->preprocessing);
  hmm->add_option("--k", h->k, "number of states")->required()->check(CLI::Range(1, 10000));
  hmm->add_option("--topology", h->topology, "left-right (the thesis') or ergodic")
      ->check(CLI::IsMember({"left-right", "ergodic"}))
      ->capture_default_str();
  hmm->add_option("--max-jump", h->max_jump, "left-right: how many states ahead one step may go")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  hmm->add_option("--reg", h->reg, "added to every covariance diagonal")->check(CLI::NonNegativeNumber)->capture_default_str();
  hmm->add_option("--tol", h->tol, "stop when the mean per-sample log-likelihood changes less (0: run --max-iter)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  hmm->add_option("--max-iter", h->max_iter, "Baum-Welch iterations at most")->check(CLI::Range(0, 100000000))->capture_default_str();
  hmm->add_option("--out", h->out, "HMM JSON")->required();
  hmm->add_flag("--json", h->json, "print a JSON summary");
  hmm->callback([h] { RunHmm(*h); });

  auto g = std::make_shared<GmraOptions>();
  CLI::App* gmra = app.add_subcommand("gmra", "GMR weighted by the HMM's forward variable (thesis eq. 2.21): outputs for an input sequence");
  gmra->add_option("HMM", g->hmm, "HMM JSON (from hmm)")->required();
  gmra->add_option("INPUT", g->input_file, "CSV with the input column (several demos: each is a sequence); used as is, in the HMM's input units")
      ->required();
  gmra->add_option("--input", g->input, "the input column of INPUT (default: the HMM's input name)");
  gmra->add_option("--features", g->features, "outputs to produce, comma-separated (default: all)")->delimiter(',');
  gmra->add_option("--covariance", g->covariance, "total (law of total covariance) or within (within-state only)")
      ->check(CLI::IsMember({"total", "within"}))
      ->capture_default_str();
  gmra->add_option("--out", g->out, "output CSV: [demo,] input, mean_<c>..., cov_<a>_<b> for a <= b")->required();
  gmra->add_flag("--json", g->json, "print a JSON summary");
  gmra->callback([g] { RunGmra(*g); });
}

}  // namespace hst::cli
