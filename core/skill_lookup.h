// Finding the skill a trainee session is scored against.
//
// A skill lives in <root>/skills/<name>/ as teacher mode writes it (core/workspace.h): model.json
// (the fitted model) and demos/ (one CSV per demonstration). A skill with demos but no model yet
// is fitted on the spot with the paper's settings (core/skill_training.h), in memory only: the
// teacher's folder is never changed from here. When the workspace has no such skill, a bundled
// example skill of that name (assets/skills/<name>/demos.csv) is used, and the note says so.
#pragma once

#include <string>
#include <vector>

#include "core/skill_model.h"
#include "core/skill_training.h"

namespace hst::core {

// clang-format off
struct LocatedSkill {
  SkillModel model;
  std::string source;                    // the file the model or the demos came from
  std::string note;                      // for the user: "fitted from demos.csv (no model.json yet)", ...
};
// clang-format on

// the paper's settings for a skill fitted here: resampling to 40, smoothing over 4, time as the
// step index, K estimated (auto)
SkillTrainingOptions PaperSkillTraining();

// skill names under <root>/skills and, after them, bundled ones not in the workspace (sorted)
std::vector<std::string> SkillNames(const std::string& root, const std::string& bundled_skills_dir = "");

// the model of skill `name`; throws InputError naming the file when it is unreadable, or listing
// the skills there are when there is no such skill
LocatedSkill LocateSkill(const std::string& root, const std::string& name, const std::string& bundled_skills_dir = "");

}  // namespace hst::core
