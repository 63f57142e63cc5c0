#include "core/skill_lookup.h"

#include <algorithm>
#include <filesystem>
#include <system_error>

#include "core/csv_io.h"
#include "core/error.h"
#include "core/model_io.h"
#include "core/workspace.h"

namespace hst::core {

namespace fs = std::filesystem;

namespace {

// bundled example skills: assets/skills/<name>/{model.json | demos.csv}
bool IsBundledSkill(const fs::path& dir) {
  std::error_code ec;
  return fs::exists(dir / "model.json", ec) || fs::exists(dir / "demos.csv", ec);
}

std::string FittedNote(const std::string& from, const SkillModel& model, int demos) {
  return "fitted from " + from + " (" + std::to_string(demos) + " demos, K = " + std::to_string(model.K()) +
         "; no model.json yet)";
}

LocatedSkill FromBundled(const fs::path& dir) {
  LocatedSkill s;
  std::error_code ec;
  if (fs::exists(dir / "model.json", ec)) {
    s.source = (dir / "model.json").string();
    s.model = LoadSkillModel(s.source);
    s.note = "the bundled example skill's model";
    return s;
  }
  s.source = (dir / "demos.csv").string();
  CsvReadOptions csv;
  csv.input_column = "t";
  csv.channels = {"x", "y", "z"};
  const DemoSet demos = ReadDemoSet(s.source, csv);
  s.model = TrainSkill(demos, PaperSkillTraining()).model;
  s.note = FittedNote("the bundled example skill's demos.csv", s.model, demos.demo_count());
  return s;
}

// a teacher-mode skill: its saved model, else its demos fitted in memory
LocatedSkill FromWorkspace(const Workspace& workspace, const std::string& name) {
  const SkillContents skill = workspace.LoadSkill(name);
  LocatedSkill s;
  if (skill.model) {
    s.source = workspace.ModelPath(name);
    s.model = *skill.model;
    return s;
  }
  if (skill.demos.demo_count() == 0) {
    std::string why = "skill '" + name + "' has no model.json and no readable demonstrations in " +
                      workspace.DemosDir(name);
    for (const std::string& problem : skill.problems) why += "; " + problem;
    throw InputError(why);
  }
  s.source = workspace.DemosDir(name);
  s.model = TrainSkill(skill.demos, PaperSkillTraining()).model;
  s.note = FittedNote("the workspace skill's demos", s.model, skill.demos.demo_count());
  return s;
}

}  // namespace

SkillTrainingOptions PaperSkillTraining() {
  SkillTrainingOptions o;
  o.preprocessing = {40, 4, TimeNormalisation::kStep};
  return o;
}

std::vector<std::string> SkillNames(const std::string& root, const std::string& bundled_skills_dir) {
  std::vector<std::string> names = Workspace(root).SkillNames();
  const std::size_t own = names.size();
  std::error_code ec;
  if (!bundled_skills_dir.empty() && fs::is_directory(bundled_skills_dir, ec)) {
    for (const auto& entry : fs::directory_iterator(bundled_skills_dir, ec)) {
      const std::string name = entry.path().filename().string();
      if (!entry.is_directory() || NameProblem(name) || !IsBundledSkill(entry.path())) continue;
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
  }
  std::sort(names.begin() + static_cast<long>(own), names.end());
  return names;
}

LocatedSkill LocateSkill(const std::string& root, const std::string& name, const std::string& bundled_skills_dir) {
  ValidateName(name, "skill");
  const Workspace workspace(root);
  std::error_code ec;
  if (fs::is_directory(workspace.SkillDir(name), ec)) return FromWorkspace(workspace, name);
  if (!bundled_skills_dir.empty() && IsBundledSkill(fs::path(bundled_skills_dir) / name))
    return FromBundled(fs::path(bundled_skills_dir) / name);
  std::string known;
  for (const std::string& n : SkillNames(root, bundled_skills_dir)) known += (known.empty() ? "" : ", ") + n;
  throw InputError("no skill '" + name + "' in " + (fs::path(root) / "skills").string() +
                   (known.empty() ? " (there are no skills yet: record and fit one in teacher mode)"
                                  : " (skills: " + known + ")"));
}

}  // namespace hst::core
