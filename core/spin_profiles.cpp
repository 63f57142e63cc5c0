#include "core/spin_profiles.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/dtw.h"
#include "core/em.h"
#include "core/error.h"
#include "core/gmr.h"
#include "core/gmra.h"
#include "core/hmm.h"
#include "core/spin_timeline.h"

namespace hst::core {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void Progress(const SpinLearnOptions& o, const std::string& stage, int done, int total) {
  if (o.progress) o.progress(stage, done, total);
}

EmOptions FitOptions(const SpinLearnOptions& o) {
  EmOptions em;
  // equal time bins: deterministic, and a natural start for a trajectory over time
  em.init = EmInit::kTimeBins;
  em.seed = o.seed;
  em.max_iter = 200;
  return em;
}

// a profile from sampled angles and forces, its phases read off its own signals
ReferenceProfile Profile(const Eigen::VectorXd& times, const Eigen::MatrixXd& q, const Eigen::MatrixXd& f) {
  return MakeReferenceProfile(times(0), times(1) - times(0), q, f, EstimateSpinTimeline(times, q, f));
}

// GMR on time of a 9-column mixture [t, q(4), f(4)]: the profile and its standard deviations
void ReproduceOnTime(const GaussianMixture& gmm, const Eigen::VectorXd& times, LearnedProfile* p) {
  const GmrResult r = GaussianMixtureRegression(gmm).Reproduce(times);
  const Eigen::Index T = times.size();
  p->reference = Profile(times, r.means.leftCols(4), r.means.rightCols(4));
  p->q_sd_rad.resize(T, 4);
  p->f_sd_N.resize(T, 4);
  for (Eigen::Index t = 0; t < T; ++t) {
    const Eigen::VectorXd sd = r.covariances[t].diagonal().cwiseMax(0.0).cwiseSqrt();
    p->q_sd_rad.row(t) = sd.head(4).transpose();
    p->f_sd_N.row(t) = sd.tail(4).transpose();
  }
}

}  // namespace

const std::vector<std::string>& SpinChannels() {
  static const std::vector<std::string> names{"q11", "q12", "q21", "q22", "fn1", "ft1", "fn2", "ft2"};
  return names;
}

DemoSet ProfileTable(const ReferenceProfile& p) {
  DemoSet set;
  set.channels = SpinChannels();
  Demonstration d;
  d.input = Eigen::VectorXd::LinSpaced(p.samples(), p.t0_s, p.t0_s + p.dt_s * (p.samples() - 1));
  d.values.resize(p.samples(), 8);
  d.values << p.q_rad, p.f_N;
  set.demos.push_back(std::move(d));
  return set;
}

ReferenceProfile ProfileFromTable(const DemoSet& table, const std::string& source) {
  if (table.channels != SpinChannels())
    throw InputError(source, 0, 0, "a spinning profile has the columns t, q11, q12, q21, q22, fn1, ft1, fn2, ft2");
  if (table.demo_count() != 1) throw InputError(source, 0, 0, "a spinning profile is one demonstration");
  const Demonstration& d = table.demos[0];
  if (d.samples() < 100) throw InputError(source, 0, 0, "a spinning profile needs at least 100 samples");
  const double dt = (d.input(d.samples() - 1) - d.input(0)) / (d.samples() - 1);
  for (int i = 1; i < d.samples(); ++i)
    if (std::abs(d.input(i) - d.input(i - 1) - dt) > 1e-6 * std::max(1.0, dt) + 1e-9)
      throw InputError(source, 0, 0, "a spinning profile must be sampled evenly (sample " + std::to_string(i + 1) + " is not)");
  return MakeReferenceProfile(d.input(0), dt, d.values.leftCols(4), d.values.rightCols(4),
                              EstimateSpinTimeline(d.input, d.values.leftCols(4), d.values.rightCols(4)));
}

SpinLearning LearnSpinProfiles(const DemoSet& demos, const SpinLearnOptions& o) {
  if (demos.channels != SpinChannels())
    throw InputError("spin learning: the demonstrations must have the channels q11 q12 q21 q22 fn1 ft1 fn2 ft2");
  if (demos.demo_count() < 1) throw InputError("spin learning: the demonstration set is empty");
  for (const Demonstration& d : demos.demos)
    if (d.samples() != demos.demos[0].samples() || d.samples() < 100)
      throw InputError("spin learning: every demonstration needs the same number of samples (at least 100)");
  SpinLearning out;
  const Eigen::VectorXd times = demos.demos[0].input;
  const int steps = (o.gmm ? 1 : 0) + (o.dtw ? 1 : 0) + (o.hmm ? 1 : 0) + 1;
  int step = 0;

  // the component count: every criterion over K = 1..kmax on the time-indexed data
  const Eigen::MatrixXd data = demos.Stacked();
  CriterionSweep sweep;
  if (o.sweep || o.K <= 0) {
    SelectionOptions sel;
    sel.method = o.criterion;
    sel.kmax = o.kmax;
    sel.lambda = o.lambda;
    sel.em = FitOptions(o);
    sel.restarts = 1;
    sel.progress = [&](const SelectionProgress& p) {
      Progress(o, "component sweep (K = 1.." + std::to_string(o.kmax) + ")", p.done, p.total);
      return true;
    };
    sweep = SweepCriteria(data, sel);
  }
  out.selection = sweep.table;
  out.chosen = sweep.chosen;
  const int by_criterion = o.criterion == SelectionMethod::kAic    ? sweep.chosen.aic
                           : o.criterion == SelectionMethod::kBic  ? sweep.chosen.bic
                           : o.criterion == SelectionMethod::kCaic ? sweep.chosen.caic
                                                                   : sweep.chosen.bic_lambda;
  out.K = o.K > 0 ? o.K : by_criterion;
  if (out.K < 1) throw InputError("spin learning: the component sweep chose no K (every fit failed)");
  const std::string criterion = o.K > 0 ? std::string("fixed") : SelectionMethodName(o.criterion);
  out.k_reason = o.K > 0 ? "K = " + std::to_string(o.K) + " as given"
                         : std::string(SelectionMethodName(o.criterion)) + " minimum over K = 1.." + std::to_string(o.kmax) +
                               (by_criterion == o.kmax ? " (at the end of the sweep)" : "");
  Progress(o, "learning", ++step, steps);

  // GMM/GMR: the sweep's model at K, or a fresh fit for a K outside it
  LearnedProfile gmm_profile;
  {
    const auto t0 = std::chrono::steady_clock::now();
    gmm_profile.method = "GMM/GMR";
    gmm_profile.K = out.K;
    gmm_profile.k_criterion = criterion;
    GaussianMixture gmm;
    if (out.K <= static_cast<int>(sweep.models.size()) && sweep.table[out.K - 1].K == out.K) {
      gmm = sweep.models[out.K - 1];
      gmm_profile.iterations = sweep.table[out.K - 1].iterations;
    } else {
      EmOptions em = FitOptions(o);
      em.components = out.K;
      const EmResult fit = FitGaussianMixture(data, em);
      gmm = fit.model;
      gmm_profile.iterations = fit.iterations;
    }
    ReproduceOnTime(gmm, times, &gmm_profile);
    gmm_profile.fit_seconds = SecondsSince(t0) + (out.K <= static_cast<int>(sweep.table.size()) ? sweep.table[out.K - 1].seconds : 0.0);
  }
  if (o.gmm) {
    out.profiles.push_back(gmm_profile);
    Progress(o, "learning", ++step, steps);
  }

  // GMM+DTW/GMR: the demos warped onto their medoid's time base first
  if (o.dtw) {
    const auto t0 = std::chrono::steady_clock::now();
    AlignOptions align;
    align.dtw.band = o.dtw_band;
    const Alignment al = AlignDemos(demos, align);
    EmOptions em = FitOptions(o);
    em.components = out.K;
    const EmResult fit = FitGaussianMixture(al.aligned.Stacked(), em);
    LearnedProfile p;
    p.method = "GMM+DTW/GMR";
    p.K = out.K;
    p.k_criterion = criterion;
    p.iterations = fit.iterations;
    ReproduceOnTime(fit.model, times, &p);
    p.fit_seconds = SecondsSince(t0);
    out.profiles.push_back(std::move(p));
    Progress(o, "learning", ++step, steps);
  }

  // HMM/GMRa: one left-right HMM per finger on its joint angles and tip forces; the forces for
  // the GMM/GMR joint-angle profile by GMRa (thesis 3.3, 3.4.4)
  if (o.hmm) {
    const auto t0 = std::chrono::steady_clock::now();
    LearnedProfile p;
    p.method = "HMM/GMRa";
    p.K = o.hmm_states > 0 ? o.hmm_states : out.K;
    p.k_criterion = o.hmm_states > 0 ? std::string("fixed") : criterion;
    const Eigen::Index T = times.size();
    Eigen::MatrixXd forces(T, 4);
    p.f_sd_N.resize(T, 4);
    p.q_sd_rad = gmm_profile.q_sd_rad;
    for (int f = 0; f < 2; ++f) {
      std::vector<Eigen::MatrixXd> sequences;
      for (const Demonstration& d : demos.demos) {
        Eigen::MatrixXd s(d.samples(), 4);
        s << d.values.col(2 * f), d.values.col(2 * f + 1), d.values.col(4 + 2 * f), d.values.col(5 + 2 * f);
        sequences.push_back(std::move(s));
      }
      HmmOptions hmm;
      hmm.states = p.K;
      hmm.topology = HmmTopology::kLeftRight;
      const HmmFit fit = FitHmm(sequences, hmm);
      p.iterations += fit.iterations;
      GmrOptions gmr;
      gmr.inputs = {0, 1};
      gmr.outputs = {2, 3};
      Eigen::MatrixXd angles(T, 2);
      angles << gmm_profile.reference.q_rad.col(2 * f), gmm_profile.reference.q_rad.col(2 * f + 1);
      const GmrResult r = Gmra(fit.model, angles, gmr);
      forces.middleCols(2 * f, 2) = r.means;
      for (Eigen::Index t = 0; t < T; ++t)
        p.f_sd_N.block(t, 2 * f, 1, 2) = r.covariances[t].diagonal().cwiseMax(0.0).cwiseSqrt().transpose();
    }
    p.reference = Profile(times, gmm_profile.reference.q_rad, forces);
    p.fit_seconds = SecondsSince(t0);
    out.profiles.push_back(std::move(p));
    Progress(o, "learning", ++step, steps);
  }
  return out;
}

}  // namespace hst::core
