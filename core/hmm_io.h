// HMM files (JSON) for GMRa.
//
// HMM JSON: the same layout as a model file with "kind": "hmm", plus "topology", "max_jump",
// "initial" (K) and "transition" (K x K, rows sum to 1); "weights" (each state's share of the
// training samples) is optional. Loading checks that initial and every transition row are
// distributions, and the emissions as for a model.
#pragma once

#include <string>
#include <string_view>

#include "core/hmm_skill_model.h"
#include "core/model_io.h"

namespace hst::core {

std::string HmmSkillModelToJson(const HmmSkillModel& model);
HmmSkillModel ParseHmmSkillModel(std::string_view json_text, const std::string& source_name,
                                 const ModelLimits& limits = {});
void SaveHmmSkillModel(const std::string& path, const HmmSkillModel& model);
HmmSkillModel LoadHmmSkillModel(const std::string& path, const ModelLimits& limits = {});

}  // namespace hst::core
