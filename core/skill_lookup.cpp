#include "core/skill_lookup.h"

#include <algorithm>
#include <filesystem>
#include <system_error>

#include "core/csv_io.h"
#include "core/error.h"
#include "core/model_io.h"
#include "core/trainee_store.h"

namespace hst::core {

namespace fs = std::filesystem;

namespace {

void AddSkillFolders(const fs::path& folder, std::vector<std::string>* names) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory() || name.empty() || name[0] == '.') continue;
    if (fs::exists(entry.path() / "model.json", ec) || fs::exists(entry.path() / "demos.csv", ec))
      if (std::find(names->begin(), names->end(), name) == names->end()) names->push_back(name);
  }
}

LocatedSkill FromFolder(const fs::path& dir, const std::string& what) {
  std::error_code ec;
  LocatedSkill s;
  if (fs::exists(dir / "model.json", ec)) {
    s.source = (dir / "model.json").string();
    s.model = LoadSkillModel(s.source);
    if (what != "workspace") s.note = "the " + what + " skill's model";
    return s;
  }
  s.source = (dir / "demos.csv").string();
  CsvReadOptions csv;
  csv.input_column = "t";
  csv.channels = {"x", "y", "z"};
  const DemoSet demos = ReadDemoSet(s.source, csv);
  s.model = TrainSkill(demos, PaperSkillTraining()).model;
  s.note = "fitted from the " + what + " skill's demos.csv (" + std::to_string(demos.demo_count()) +
           " demos, K = " + std::to_string(s.model.K()) + "; no model.json yet)";
  return s;
}

}  // namespace

SkillTrainingOptions PaperSkillTraining() {
  SkillTrainingOptions o;
  o.preprocessing = {40, 4, TimeNormalisation::kStep};
  return o;
}

std::vector<std::string> SkillNames(const std::string& root, const std::string& bundled_skills_dir) {
  std::vector<std::string> names;
  AddSkillFolders(fs::path(root) / "skills", &names);
  std::sort(names.begin(), names.end());
  const std::size_t own = names.size();
  if (!bundled_skills_dir.empty()) AddSkillFolders(bundled_skills_dir, &names);
  std::sort(names.begin() + static_cast<long>(own), names.end());
  return names;
}

LocatedSkill LocateSkill(const std::string& root, const std::string& name, const std::string& bundled_skills_dir) {
  ValidateStoreName(name, "skill");
  std::error_code ec;
  const fs::path own = fs::path(root) / "skills" / name;
  if (fs::exists(own / "model.json", ec) || fs::exists(own / "demos.csv", ec)) return FromFolder(own, "workspace");
  if (!bundled_skills_dir.empty()) {
    const fs::path bundled = fs::path(bundled_skills_dir) / name;
    if (fs::exists(bundled / "model.json", ec) || fs::exists(bundled / "demos.csv", ec))
      return FromFolder(bundled, "bundled example");
  }
  std::string known;
  for (const std::string& n : SkillNames(root, bundled_skills_dir)) known += (known.empty() ? "" : ", ") + n;
  throw InputError("no skill '" + name + "' in " + (fs::path(root) / "skills").string() +
                   (known.empty() ? " (there are no skills yet: record and fit one in teacher mode)"
                                  : " (skills: " + known + ")"));
}

}  // namespace hst::core
