// Teaching a skill from demonstrations: the one pipeline the CLI's `fit`, its `demo` and the
// app's teacher mode share.
//
//   raw demos -> preprocess (resample, smooth, time; core/preprocess.h)
//             -> optionally align to the medoid by DTW (core/dtw.h)
//             -> K: given, or estimated (core/model_selection.h: direction, sweeps, incremental, auto)
//             -> EM (core/em.h), best of `restarts` k-means seeds (the same seeds as the sweep, so the
//                fitted model is the sweep's model at that K)
//             -> SkillModel with its selection table, training statistics, input range, expected
//                duration and the score each raw demo gets as a trial (expected_loglik_mean)
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/demo_set.h"
#include "core/em.h"
#include "core/model_selection.h"
#include "core/preprocess.h"
#include "core/scoring.h"
#include "core/skill_model.h"

namespace hst::core {

// clang-format off
struct SkillTrainingOptions {
  PreprocessOptions preprocessing;         // applied to every demo (and later to every trial)
  bool align_dtw = false;                  // align the preprocessed demos to their medoid first
  int components = 0;                      // K; 0 = estimate it with `selection`
  SelectionOptions selection;              // method, kmax, lambda, direction settings, progress;
                                           // its em and restarts are taken from below
  EmOptions em;                            // init (kKMeans, kTimeBins or kGiven with `initial`),
                                           // seed, tol, reg, max_iter; components is set from K
  int restarts = 3;                        // EM fits from seeds seed, seed+1, ... (k-means init);
                                           // the highest likelihood is kept
};

struct SkillTrainingResult {
  SkillModel model;                        // what `fit --out` saves
  DemoSet prepared;                        // the demos as fitted (preprocessed, aligned)
  std::optional<SelectionResult> selection;  // when K was estimated
  EmResult fit;                            // the EM fit kept
  std::vector<TrialScore> demo_scores;     // each raw demo scored as a trial                   (M)
  std::vector<std::string> notes;          // things the user should know (EM warnings, capped K)
};
// clang-format on

// the name recorded in a model for an EM start: "kmeans", "tbins" or "file"
const char* EmInitName(EmInit init);

// the whole pipeline; throws InputError for bad demos or options (too few demos or points, a
// given start whose K or D does not match, ...)
SkillTrainingResult TrainSkill(const DemoSet& demos, const SkillTrainingOptions& options);

// the selection record a model file stores, from a selection result
SelectionRecord ToSelectionRecord(const SelectionResult& result, const SelectionOptions& options);

}  // namespace hst::core
