// The thesis' three learners on the hand's demonstrations (ch. 3), wired from the learning core:
//   GMM/GMR      a GMM on [t, 4 joint angles, 4 tip forces] of every demo, GMR on time
//   GMM+DTW/GMR  the same after aligning the demos to their medoid by DTW
//   HMM/GMRa     a left-right HMM per finger on [2 joint angles, 2 tip forces] (no time), GMRa
//                giving the forces from the GMM/GMR joint-angle profile as input (thesis 3.4.4)
// The component count comes from a sweep of every criterion (AIC, BIC, CAIC, the thesis'
// BIC_lambda with lambda = 0.01), shown side by side; one K is used for every learner, as in
// the thesis (K = 5 there).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/demo_set.h"
#include "core/model_selection.h"
#include "core/spin_params.h"
#include "core/spin_session.h"

namespace hst::core {

// clang-format off
struct SpinLearnOptions {
  int K = 0;                              // components; 0: the sweep's choice by `criterion`
  bool sweep = true;                      // run the criterion sweep (always when K = 0)
  SelectionMethod criterion = SelectionMethod::kBicLambda;  // aic, bic, caic or bic-lambda
  int kmax = 12;                          // the sweep covers K = 1..kmax
  double lambda = 0.01;                   // BIC_lambda's scale (thesis eq. 3.2)
  int hmm_states = 0;                     // states per finger HMM; 0: K
  int dtw_band = 400;                     // Sakoe-Chiba half-width in samples (0.4 s at 1 kHz)
  bool gmm = true, dtw = true, hmm = true;  // which learners to run
  std::uint64_t seed = 1;
  // stage name, done, total (after each fit)
  std::function<void(const std::string&, int, int)> progress;
};

struct SpinLearning {
  std::vector<LearnedProfile> profiles;   // in the order GMM/GMR, GMM+DTW/GMR, HMM/GMRa
  std::vector<CriterionRow> selection;    // the sweep, K = 1..kmax
  ChosenK chosen;                         // the K each criterion picks
  int K = 0;                              // the K used
  std::string k_reason;                   // why that K
};
// clang-format on

// learn the profiles from demonstrations with channels q11 q12 q21 q22 fn1 ft1 fn2 ft2 on a time
// input sampled alike in every demo (as RecordDemonstrations writes them); each profile's phase
// times are read off its own signals (core/spin_timeline.h). Throws InputError when the set has
// other channels, unequal or too few samples, or a profile shows no spin.
SpinLearning LearnSpinProfiles(const DemoSet& demos, const SpinLearnOptions& options);

// a profile as a one-demo table on time: channels q11 q12 q21 q22 fn1 ft1 fn2 ft2 (what `spin fit`
// writes as CSV), and back; reading checks the channels and an even sampling and reads the
// phases off the signals. Throws InputError naming `source` when the table is not a profile.
DemoSet ProfileTable(const ReferenceProfile& profile);
ReferenceProfile ProfileFromTable(const DemoSet& table, const std::string& source);

// the channel names of a spinning demonstration or profile
const std::vector<std::string>& SpinChannels();

}  // namespace hst::core
