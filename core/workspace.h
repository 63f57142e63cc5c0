// The workspace: the folder where the app keeps what teachers and trainees make.
//
//   <root>/skills/<skill>/demos/<demo>.csv   one demonstration per file (the recorder's 1 kHz CSV,
//                                            or t,x,y,z); read in byte order of the file names
//   <root>/skills/<skill>/model.json         the fitted model (core/model_io.h)
//   <root>/skills/<skill>/notes.txt          free text for the teacher
//   <root>/skills/<skill>/trash/             demos deleted in the app (restorable; never erased)
//   <root>/trainees/<trainee>/               the trainee's sessions (trainee mode)
//
// Names of skills, trainees and demos are validated before any path is built from them, so a
// hostile name cannot escape the workspace, and every path is checked not to lead out of it
// through a symbolic link (core/confined_path.h): such a skill, demo or model is refused with an
// InputError (or reported in SkillContents::problems) and nothing outside is read or written. Every write is atomic (core/atomic_file.h). Loading
// a skill never fails because of one bad file: corrupt demos or a corrupt model are reported in
// SkillContents::problems (file, line, what) and skipped.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/demo_set.h"
#include "core/skill_model.h"

namespace hst::core {

// why `name` cannot name a skill, trainee or demo, or nullopt when it can: 1..64 characters of
// letters, digits, space, '.', '_' or '-', starting with a letter or digit, not ending in a space
// or '.', no '/' or '\\' or control characters (so no "..", no absolute paths)
std::optional<std::string> NameProblem(std::string_view name);
// throws InputError "<what> name "<name>": <problem>" when NameProblem finds one
void ValidateName(std::string_view name, std::string_view what);

// clang-format off
struct DemoFile {
  std::string name;                          // file stem, e.g. "demo_03" (also the demo's label)
  std::string path;                          // full path of the CSV
  int samples = 0;                           // rows read
  double duration_s = 0.0;                   // last input minus first
};

struct SkillContents {
  std::string name;                          // the skill
  DemoSet demos;                             // input t (s), channels x, y, z (m), one per good file  (M)
  std::vector<DemoFile> files;               // where each demo came from, same order                  (M)
  std::optional<SkillModel> model;           // model.json when present and valid
  std::string notes;                         // notes.txt (empty when absent)
  std::vector<DemoFile> interrupted;         // demos/<demo>.csv.partial: recordings cut off by a crash,
                                             // readable up to the last flush; not used as demos
                                             // (samples 0 when nothing readable reached the disk)
  std::vector<std::string> problems;         // one sentence per file that was skipped (names the file)
};

struct WorkspaceInit {
  bool created = false;                      // the workspace folder did not exist before
  std::vector<std::string> copied_skills;    // bundled example skills copied on this first start
  std::vector<std::string> problems;         // what could not be set up (read-only folder, ...)
};
// clang-format on

class Workspace {
 public:
  explicit Workspace(std::string root);
  const std::string& root() const { return root_; }

  // make sure skills/ and trainees/ exist; on the first start (no skills/ folder yet) copy every
  // bundled skill from assets_dir/skills/<name>/demos.csv (one file with a demo column) as
  // skills/<name>/demos/demo_NN.csv. Problems are reported, never thrown.
  WorkspaceInit Initialise(const std::string& assets_dir) const;

  // paths; the name is validated (InputError for a bad one)
  std::string SkillDir(std::string_view skill) const;
  std::string DemosDir(std::string_view skill) const;
  std::string ModelPath(std::string_view skill) const;
  std::string NotesPath(std::string_view skill) const;
  std::string TraineeDir(std::string_view trainee) const;

  // folders under skills/ and trainees/ with valid names, sorted; others are ignored
  std::vector<std::string> SkillNames() const;
  std::vector<std::string> TraineeNames() const;

  // create skills/<name>/demos (InputError when the name is bad, the skill exists or the folder
  // cannot be written)
  void CreateSkill(std::string_view skill) const;
  void CreateTrainee(std::string_view trainee) const;

  // everything of one skill; InputError only when the skill itself does not exist or its name is bad
  SkillContents LoadSkill(std::string_view skill) const;

  // the path for the next recording, demos/demo_NN.csv with NN one past the highest in use
  // (also counting the trash and interrupted recordings, so neither is ever overwritten)
  std::string NextDemoPath(std::string_view skill) const;
  // move a demo to trash/ (undo-safe delete); returns the path it now has
  std::string DiscardDemo(std::string_view skill, std::string_view demo) const;
  // move the newest file of that name back from trash/ into demos/
  void RestoreDemo(std::string_view skill, std::string_view demo) const;
  // names of the discarded demos, sorted
  std::vector<std::string> DiscardedDemos(std::string_view skill) const;
  // rename demos/<demo>.csv to demos/<new_name>.csv (InputError when taken or invalid)
  void RenameDemo(std::string_view skill, std::string_view demo, std::string_view new_name) const;
  // keep an interrupted recording: demos/<demo>.csv.partial becomes demos/<demo>.csv (InputError
  // when there is none, the name is taken, or it holds no readable sample)
  void KeepInterruptedRecording(std::string_view skill, std::string_view demo) const;

  void SaveModel(std::string_view skill, const SkillModel& model) const;
  void SaveNotes(std::string_view skill, std::string_view notes) const;

 private:
  // `path` when it stays in the workspace (core/confined_path.h), else InputError
  std::string Inside(const std::filesystem::path& path) const;

  std::string root_;
};

// one recording as a demonstration: the t,x,y,z columns of a recorder CSV (or any CSV with them)
Demonstration LoadDemoFile(const std::string& path);

}  // namespace hst::core
