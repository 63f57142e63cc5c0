// From a teacher's demonstrations to a complete SkillModel: preprocess (the paper's resampling to
// 40 samples, smoothing over 4, time as the step index by default), choose K
// (core/model_selection.h) unless it is fixed, fit the mixture by EM, and record what trainee
// scoring needs: the training input range, the teacher's own mean score (the "expected
// likelihood" line of the paper's Figs. 11-12) and the demos' duration.
#pragma once

#include <optional>

#include "core/demo_set.h"
#include "core/em.h"
#include "core/model_selection.h"
#include "core/skill_model.h"

namespace hst::core {

// clang-format off
struct SkillTrainingOptions {
  PreprocessOptions preprocessing{40, 4, TimeNormalisation::kStep};  // the paper's settings
  SelectionOptions selection;            // how K is chosen (method auto by default)
  std::optional<int> components;         // a fixed K instead of selecting one
};

struct SkillTrainingResult {
  SkillModel model;                      // ready to save, reproduce and score against
  SelectionResult selection;             // what the selection saw (empty with a fixed K)
  EmResult fit;                          // the final EM fit at K
};
// clang-format on

// throws InputError for unusable demos (too short to preprocess, non-finite) or options
SkillTrainingResult TrainSkillModel(const DemoSet& demos, const SkillTrainingOptions& options = {});

}  // namespace hst::core
