#include "core/workspace.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

#include "core/atomic_file.h"
#include "core/confined_path.h"
#include "core/csv_io.h"
#include "core/error.h"
#include "core/model_io.h"
#include "core/printable_text.h"

namespace hst::core {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxNameLength = 64;
constexpr std::size_t kMaxNotesBytes = 1u << 20;

// ASCII only, whatever the locale: std::isalnum would accept 0xE9 under Latin-1, and a name must
// mean the same file on every machine the workspace is copied to
bool AsciiAlnum(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'); }

bool NameCharacter(char c) { return AsciiAlnum(c) || c == ' ' || c == '.' || c == '_' || c == '-'; }

// CON, PRN, AUX, NUL, COM1..9, LPT1..9, alone or before an extension: device names on Windows,
// where a workspace copied there could not hold such a folder or file
bool WindowsDeviceName(std::string_view name) {
  std::string base(name.substr(0, name.find('.')));
  while (!base.empty() && base.back() == ' ') base.pop_back();
  for (char& c : base)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  if (base == "CON" || base == "PRN" || base == "AUX" || base == "NUL") return true;
  return base.size() == 4 && (base.rfind("COM", 0) == 0 || base.rfind("LPT", 0) == 0) && base[3] >= '1' && base[3] <= '9';
}

// a name as it can be shown in a message: at most 64 characters, other than printable ASCII as \xNN
std::string Shown(std::string_view name) { return PrintableText(name, kMaxNameLength); }

// the folders of `dir` whose names are valid, sorted; missing dir = none
std::vector<std::string> ValidSubfolders(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (it->is_directory(ec) && !NameProblem(name)) names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

// the .csv stems of `dir` with valid names, sorted by byte order; files with invalid names are
// added to *skipped (when given) with the reason
std::vector<std::string> CsvStems(const fs::path& dir, std::vector<std::string>* skipped = nullptr) {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    if (p.extension() != ".csv" || !it->is_regular_file(ec)) continue;
    const std::string stem = p.stem().string();
    const auto problem = NameProblem(stem);
    if (!problem) names.push_back(stem);
    else if (stem.front() == '.') continue;  // hidden files (editors', other systems') are not demos
    else if (skipped) skipped->push_back("skipped " + (dir / Shown(p.filename().string())).string() + ": not a valid demo name: " + *problem);
  }
  std::sort(names.begin(), names.end());
  return names;
}

// the stems of `dir`'s "<stem>.csv.partial" files (the recorder's file while it records) with valid
// names, sorted
std::vector<std::string> PartialStems(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  constexpr std::string_view kSuffix = ".csv.partial";
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= kSuffix.size() || name.compare(name.size() - kSuffix.size(), kSuffix.size(), kSuffix) != 0 ||
        !it->is_regular_file(ec))
      continue;
    const std::string stem = name.substr(0, name.size() - kSuffix.size());
    if (!NameProblem(stem)) names.push_back(stem);
  }
  std::sort(names.begin(), names.end());
  return names;
}

// NN of "demo_NN" (0 when the name has another form)
int DemoNumber(const std::string& stem) {
  if (stem.rfind("demo_", 0) != 0 || stem.size() == 5) return 0;
  int n = 0;
  for (std::size_t i = 5; i < stem.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(stem[i])) || n > 1'000'000) return 0;
    n = n * 10 + (stem[i] - '0');
  }
  return n;
}

void CreateFolder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir.string(), 0, 0, "cannot create the folder: " + DescribeFileError(ec.value()));
}

void MoveFile(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec) throw InputError(from.string(), 0, 0, "cannot move it to " + to.string() + ": " + ec.message());
}

}  // namespace

std::optional<std::string> NameProblem(std::string_view name) {
  if (name.empty()) return "it is empty";
  if (name.size() > kMaxNameLength) return "it is longer than 64 characters";
  for (char c : name) {
    if (c == '/' || c == '\\') return "it may not contain '/' or '\\' (a name is one folder or file, not a path)";
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return "it may not contain control characters";
    if (static_cast<unsigned char>(c) >= 0x80) return "use ASCII letters, digits, space, '.', '_' or '-' only";
    if (!NameCharacter(c)) return "use letters, digits, space, '.', '_' or '-' only";
  }
  if (!AsciiAlnum(name.front())) return "it must start with a letter or digit";
  if (name.back() == ' ' || name.back() == '.') return "it may not end with a space or '.'";
  if (WindowsDeviceName(name)) return "it is a reserved device name on Windows (CON, PRN, AUX, NUL, COM1..9, LPT1..9)";
  return std::nullopt;
}

void ValidateName(std::string_view name, std::string_view what) {
  if (const auto problem = NameProblem(name))
    throw InputError(std::string(what) + " name \"" + Shown(name) + "\": " + *problem);
}

Workspace::Workspace(std::string root) : root_(std::move(root)) {}

WorkspaceInit Workspace::Initialise(const std::string& assets_dir) const {
  WorkspaceInit init;
  std::error_code ec;
  const fs::path root(root_), skills = root / "skills";
  init.created = !fs::exists(root, ec);
  const bool first_start = !fs::exists(skills, ec);
  for (const fs::path& dir : {root, skills, root / "trainees"}) {
    if (!LeadsInside(root_, dir.string())) {
      init.problems.push_back(dir.string() + ": leads outside the workspace through a symbolic link; not used");
      return init;
    }
    fs::create_directories(dir, ec);
    if (ec) {
      init.problems.push_back(dir.string() + ": cannot create the folder: " + ec.message());
      return init;
    }
  }
  if (!first_start) return init;
  // first start: the bundled example skills, so there is something to look at
  for (const std::string& name : ValidSubfolders(fs::path(assets_dir) / "skills")) {
    const fs::path source = fs::path(assets_dir) / "skills" / name / "demos.csv";
    try {
      CsvReadOptions options;
      options.channels = {"x", "y", "z"};
      const DemoSet set = ReadDemoSet(source.string(), options);
      WriteDemoSetFolder(DemosDir(name), set);
      init.copied_skills.push_back(name);
    } catch (const InputError& e) {
      init.problems.push_back(std::string("bundled skill \"") + name + "\" not copied: " + e.what());
    }
  }
  return init;
}

// every path below is checked to stay in the workspace (core/confined_path.h)
std::string Workspace::SkillDir(std::string_view skill) const {
  ValidateName(skill, "skill");
  return ConfinedPath(root_, (fs::path(root_) / "skills" / std::string(skill)).string());
}

std::string Workspace::DemosDir(std::string_view skill) const { return ConfinedPath(root_, SkillDir(skill) + "/demos"); }
std::string Workspace::ModelPath(std::string_view skill) const { return ConfinedPath(root_, SkillDir(skill) + "/model.json"); }
std::string Workspace::NotesPath(std::string_view skill) const { return ConfinedPath(root_, SkillDir(skill) + "/notes.txt"); }

std::string Workspace::TraineeDir(std::string_view trainee) const {
  ValidateName(trainee, "trainee");
  return ConfinedPath(root_, (fs::path(root_) / "trainees" / std::string(trainee)).string());
}

std::string Workspace::Inside(const fs::path& path) const { return ConfinedPath(root_, path.string()); }

std::vector<std::string> Workspace::SkillNames() const { return ValidSubfolders(fs::path(root_) / "skills"); }
std::vector<std::string> Workspace::TraineeNames() const { return ValidSubfolders(fs::path(root_) / "trainees"); }

void Workspace::CreateSkill(std::string_view skill) const {
  const fs::path dir = SkillDir(skill);
  std::error_code ec;
  if (fs::exists(dir, ec)) throw InputError("a skill named \"" + std::string(skill) + "\" exists already");
  CreateFolder(dir / "demos");
}

void Workspace::CreateTrainee(std::string_view trainee) const {
  const fs::path dir = TraineeDir(trainee);
  std::error_code ec;
  if (fs::exists(dir, ec)) throw InputError("a trainee named \"" + std::string(trainee) + "\" exists already");
  CreateFolder(dir);
}

Demonstration LoadDemoFile(const std::string& path) {
  CsvReadOptions options;
  options.input_column = "t";
  options.channels = {"x", "y", "z"};
  DemoSet set = ReadDemoSet(path, options);
  if (set.demo_count() != 1)
    throw InputError(path, 0, 0, "holds " + std::to_string(set.demo_count()) + " demonstrations, expected one");
  return std::move(set.demos.front());
}

SkillContents Workspace::LoadSkill(std::string_view skill) const {
  const fs::path dir = SkillDir(skill);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError("there is no skill \"" + std::string(skill) + "\" in " + root_);
  SkillContents out;
  out.name = std::string(skill);
  out.demos.input_name = "t";
  out.demos.channels = {"x", "y", "z"};
  // a link leading out of the workspace costs that file (or folder), not the whole skill
  std::vector<std::string> stems;
  if (LeadsInside(root_, (dir / "demos").string()))
    stems = CsvStems(dir / "demos", &out.problems);
  else
    out.problems.push_back((dir / "demos").string() + ": leads outside the workspace through a symbolic link; no demos read");
  for (const std::string& stem : stems) {
    const std::string path = (dir / "demos" / (stem + ".csv")).string();
    try {
      Demonstration demo = LoadDemoFile(Inside(path));
      const int T = demo.samples();
      out.files.push_back({stem, path, T, demo.input(T - 1) - demo.input(0)});
      out.demos.demos.push_back(std::move(demo));
    } catch (const InputError& e) {
      out.problems.push_back(std::string("skipped ") + e.what());
    }
  }
  for (const std::string& stem : PartialStems(dir / "demos")) {
    const std::string path = (dir / "demos" / (stem + ".csv.partial")).string();
    DemoFile file{stem, path, 0, 0.0};
    try {
      const Demonstration demo = LoadDemoFile(Inside(path));
      file.samples = demo.samples();
      file.duration_s = demo.input(file.samples - 1) - demo.input(0);
    } catch (const InputError&) {
      // killed before the first rows reached the disk (or a link out of the workspace): nothing to keep
    }
    out.interrupted.push_back(std::move(file));
  }
  const std::string model = (dir / "model.json").string();
  if (fs::exists(model, ec)) {
    try {
      out.model = LoadSkillModel(Inside(model));
    } catch (const InputError& e) {
      out.problems.push_back(std::string("model not loaded: ") + e.what());
    }
  }
  const std::string notes = (dir / "notes.txt").string();
  if (fs::exists(notes, ec)) {
    try {
      out.notes = ReadFileLimited(Inside(notes), kMaxNotesBytes);
    } catch (const InputError& e) {
      out.problems.push_back(std::string("notes not loaded: ") + e.what());
    }
  }
  return out;
}

std::string Workspace::NextDemoPath(std::string_view skill) const {
  const fs::path dir = SkillDir(skill);
  int highest = 0;
  for (const fs::path& sub : {dir / "demos", dir / "trash"})
    for (const std::string& stem : CsvStems(Inside(sub))) highest = std::max(highest, DemoNumber(stem));
  // an interrupted recording keeps its number: the recorder truncates the .partial it opens
  for (const std::string& stem : PartialStems(Inside(dir / "demos"))) highest = std::max(highest, DemoNumber(stem));
  CreateFolder(Inside(dir / "demos"));
  std::string number = std::to_string(highest + 1);
  if (number.size() < 2) number.insert(0, "0");
  return (dir / "demos" / ("demo_" + number + ".csv")).string();
}

std::string Workspace::DiscardDemo(std::string_view skill, std::string_view demo) const {
  ValidateName(demo, "demo");
  const fs::path dir = SkillDir(skill);
  const fs::path from = Inside(dir / "demos" / (std::string(demo) + ".csv"));
  std::error_code ec;
  if (!fs::exists(from, ec)) throw InputError(from.string(), 0, 0, "no such demonstration");
  CreateFolder(Inside(dir / "trash"));
  // never overwrite an earlier discarded file of the same name
  fs::path to = dir / "trash" / (std::string(demo) + ".csv");
  for (int i = 2; fs::exists(to, ec); ++i) to = dir / "trash" / (std::string(demo) + "~" + std::to_string(i) + ".csv");
  MoveFile(from, Inside(to));
  return to.string();
}

void Workspace::RestoreDemo(std::string_view skill, std::string_view demo) const {
  ValidateName(demo, "demo");
  const fs::path dir = SkillDir(skill);
  const fs::path to = Inside(dir / "demos" / (std::string(demo) + ".csv"));
  std::error_code ec;
  if (fs::exists(to, ec)) throw InputError(to.string(), 0, 0, "exists already; rename it first");
  // the newest discard of that name: demo~N with the highest N, else demo
  fs::path from = dir / "trash" / (std::string(demo) + ".csv");
  if (!fs::exists(from, ec)) throw InputError(from.string(), 0, 0, "no such discarded demonstration");
  for (int i = 2;; ++i) {
    const fs::path next = dir / "trash" / (std::string(demo) + "~" + std::to_string(i) + ".csv");
    if (!fs::exists(next, ec)) break;
    from = next;
  }
  MoveFile(Inside(from), to);
}

std::vector<std::string> Workspace::DiscardedDemos(std::string_view skill) const {
  std::vector<std::string> names;
  std::error_code ec;
  const fs::path dir = Inside(fs::path(SkillDir(skill)) / "trash");
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() != ".csv") continue;
    std::string stem = it->path().stem().string();
    stem = stem.substr(0, stem.find('~'));
    if (!NameProblem(stem) && std::find(names.begin(), names.end(), stem) == names.end()) names.push_back(stem);
  }
  std::sort(names.begin(), names.end());
  return names;
}

void Workspace::RenameDemo(std::string_view skill, std::string_view demo, std::string_view new_name) const {
  ValidateName(demo, "demo");
  ValidateName(new_name, "demo");
  const fs::path dir = DemosDir(skill);
  const fs::path from = Inside(dir / (std::string(demo) + ".csv")), to = Inside(dir / (std::string(new_name) + ".csv"));
  std::error_code ec;
  if (!fs::exists(from, ec)) throw InputError(from.string(), 0, 0, "no such demonstration");
  if (fs::exists(to, ec)) throw InputError(to.string(), 0, 0, "a demonstration of that name exists already");
  MoveFile(from, to);
}

void Workspace::KeepInterruptedRecording(std::string_view skill, std::string_view demo) const {
  ValidateName(demo, "demo");
  const fs::path dir = fs::path(SkillDir(skill)) / "demos";
  const fs::path from = dir / (std::string(demo) + ".csv.partial"), to = dir / (std::string(demo) + ".csv");
  std::error_code ec;
  if (!fs::exists(from, ec)) throw InputError(from.string(), 0, 0, "no such interrupted recording");
  if (fs::exists(to, ec)) throw InputError(to.string(), 0, 0, "a demonstration of that name exists already");
  LoadDemoFile(from.string());  // throws when nothing readable reached the disk
  MoveFile(from, to);
}

void Workspace::SaveModel(std::string_view skill, const SkillModel& model) const {
  SaveSkillModel(ModelPath(skill), model);
}

void Workspace::SaveNotes(std::string_view skill, std::string_view notes) const {
  WriteFileAtomic(NotesPath(skill), notes);
}

}  // namespace hst::core
