// A learned HMM skill for GMRa (thesis Sec. 2.3 and eq. 2.21): the hidden Markov model over
// [input, channels...] plus the columns and preprocessing it was trained with. Stored by
// core/hmm_io.h.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/hmm.h"
#include "core/preprocess.h"
#include "core/skill_model.h"

namespace hst::core {

// clang-format off

// how Baum-Welch went
struct HmmTrainingRecord {
  double loglik = 0.0;                   // total log-likelihood of the training sequences
  double loglik_mean = 0.0;              // per sample
  int iterations = 0;                    // Baum-Welch iterations run
  bool converged = false;                // stopped by tol rather than max_iter
  double seconds = 0.0;                  // wall time, s
  int n = 0;                             // training samples
  int demos = 0;                         // sequences
  double tol = 1e-6;
  double reg = 1e-6;
  int max_iter = 100;
};

// an HMM over [input, channels...] for GMRa (thesis Sec. 2.3): states with Gaussian emissions
struct HmmSkillModel {
  std::vector<std::string> features;     // column names, the input first                     (D)
  HiddenMarkovModel hmm;                 // states, transition, initial                         (K, D)
  std::string topology = "left-right";   // left-right | ergodic
  int max_jump = 1;                      // left-right: states a step may advance
  PreprocessOptions preprocessing;       // applied to the training demos
  std::optional<HmmTrainingRecord> training;
  std::optional<InputRange> input_range; // training inputs after preprocessing

  int K() const { return hmm.K(); }
  int D() const { return hmm.D(); }
  const std::string& input_name() const { return features.front(); }
  std::vector<std::string> output_names() const { return {features.begin() + 1, features.end()}; }
};

// clang-format on

}  // namespace hst::core
