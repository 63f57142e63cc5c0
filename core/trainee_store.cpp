#include "core/trainee_store.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "core/atomic_file.h"
#include "core/confined_path.h"
#include "core/csv_io.h"
#include "core/error.h"
#include "core/json_detail.h"
#include "core/model_io.h"

namespace hst::core {

namespace fs = std::filesystem;
using detail::Json;
using detail::JsonReader;

namespace {

constexpr int kSchemaVersion = 1;
constexpr std::size_t kMaxJsonBytes = 1u << 20;  // profiles, sessions and trial records are small

std::string Join(const std::string& a, const std::string& b) { return (fs::path(a) / b).string(); }

void MakeFolder(const std::string& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec) throw InputError(path + ": cannot create the folder: " + DescribeFileError(ec.value()));
}

// a folder being built before it is renamed into place: ".<final name>.<pid>.tmp"
std::string StagingName(const std::string& final_name) {
  return "." + final_name + "." + std::to_string(::getpid()) + ".tmp";
}

// staging folders in `parent` left by processes that are gone (killed while creating), removed
void RemoveStaleStagingFolders(const fs::path& parent) {
  std::error_code ec;
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() < 6 || name[0] != '.' || name.compare(name.size() - 4, 4, ".tmp") != 0) continue;
    const std::string rest = name.substr(0, name.size() - 4);
    const std::size_t dot = rest.rfind('.');
    if (dot == std::string::npos || dot + 1 == rest.size()) continue;
    const std::string digits = rest.substr(dot + 1);
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t owner = static_cast<pid_t>(std::stol(digits));
    if (owner <= 0 || owner == ::getpid() || ::kill(owner, 0) == 0 || errno != ESRCH) continue;
    stale.push_back(it->path());
  }
  for (const fs::path& p : stale) fs::remove_all(p, ec);
}

// publish a fully written staging folder under its final name (atomic), durably
void PublishFolder(const fs::path& staging, const fs::path& final_dir) {
  std::error_code ec;
  fs::rename(staging, final_dir, ec);
  if (ec) {
    fs::remove_all(staging, ec);
    throw InputError(final_dir.string() + ": cannot create the folder: " + DescribeFileError(ec.value()));
  }
  SyncFolder(final_dir.parent_path().string());
}

// the parsed document of a small JSON file of ours: an object with the expected kind and version
Json ParseDocument(std::string_view text, const char* kind, const JsonReader& r) {
  const Json doc = r.Parse(text);
  r.Object(doc, "");
  const long version = r.Integer(r.Member(doc, "schema_version", ""), "schema_version", 1, 1000000);
  if (version > kSchemaVersion)
    r.Fail("schema_version", "is " + std::to_string(version) + "; this program reads version " +
                                 std::to_string(kSchemaVersion) + " (a newer program wrote it)");
  const std::string k = r.String(r.Member(doc, "kind", ""), "kind");
  if (k != kind) r.Fail("kind", "is '" + k + "', expected '" + kind + "'");
  return doc;
}

Json PlanToJson(const SessionPlan& p) {
  const GuidanceSchedule& s = p.schedule;
  return {{"skill", p.skill},
          {"condition", SessionConditionName(p.condition)},
          {"phase", SessionPhaseName(p.phase)},
          {"trials", p.trials},
          {"device", p.device},
          {"schedule",
           {{"kind", ScheduleKindName(s.kind)},
            {"gain", s.gain},
            {"fading", {{"first_gain", s.fading.first_gain}, {"last_gain", s.fading.last_gain}, {"trials", s.fading.trials}}},
            {"assist",
             {{"inside_sigma", s.assist.inside_sigma},
              {"outside_sigma", s.assist.outside_sigma},
              {"min_gain", s.assist.min_gain},
              {"tube_floor_m", s.assist.tube_floor_m}}}}}};
}

// a value the user could have typed wrong gets the parser's sentence, prefixed by file and path
template <typename T, typename F>
T ParseName(const JsonReader& r, const Json& v, const std::string& path, F parse) {
  const std::string text = r.String(v, path);
  try {
    return parse(text);
  } catch (const InputError& e) {
    r.Fail(path, e.what());
  }
}

SessionPlan PlanFromJson(const JsonReader& r, const Json& v) {
  r.Object(v, "plan");
  SessionPlan p;
  p.skill = r.String(r.Member(v, "skill", "plan"), "plan.skill");
  try {
    ValidateName(p.skill, "skill");
  } catch (const InputError& e) {
    r.Fail("plan.skill", e.what());
  }
  p.condition = ParseName<SessionCondition>(r, r.Member(v, "condition", "plan"), "plan.condition", ParseSessionCondition);
  p.phase = ParseName<SessionPhase>(r, r.Member(v, "phase", "plan"), "plan.phase", ParseSessionPhase);
  p.trials = static_cast<int>(r.Integer(r.Member(v, "trials", "plan"), "plan.trials", 1, 100000));
  if (const Json* d = r.Optional(v, "device")) p.device = r.String(*d, "plan.device");
  if (const Json* s = r.Optional(v, "schedule")) {
    r.Object(*s, "plan.schedule");
    GuidanceSchedule& g = p.schedule;
    g.kind = ParseName<ScheduleKind>(r, r.Member(*s, "kind", "plan.schedule"), "plan.schedule.kind", ParseScheduleKind);
    if (const Json* x = r.Optional(*s, "gain")) g.gain = r.Number(*x, "plan.schedule.gain");
    if (const Json* f = r.Optional(*s, "fading")) {
      r.Object(*f, "plan.schedule.fading");
      g.fading.first_gain = r.Number(r.Member(*f, "first_gain", "plan.schedule.fading"), "plan.schedule.fading.first_gain");
      g.fading.last_gain = r.Number(r.Member(*f, "last_gain", "plan.schedule.fading"), "plan.schedule.fading.last_gain");
      g.fading.trials =
          static_cast<int>(r.Integer(r.Member(*f, "trials", "plan.schedule.fading"), "plan.schedule.fading.trials", 1, 100000));
    }
    if (const Json* a = r.Optional(*s, "assist")) {
      r.Object(*a, "plan.schedule.assist");
      const std::string at = "plan.schedule.assist";
      g.assist.inside_sigma = r.Number(r.Member(*a, "inside_sigma", at), at + ".inside_sigma");
      g.assist.outside_sigma = r.Number(r.Member(*a, "outside_sigma", at), at + ".outside_sigma");
      g.assist.min_gain = r.Number(r.Member(*a, "min_gain", at), at + ".min_gain");
      g.assist.tube_floor_m = r.Number(r.Member(*a, "tube_floor_m", at), at + ".tube_floor_m");
    }
    if (g.gain < 0 || g.fading.first_gain < 0 || g.fading.last_gain < 0 || g.assist.min_gain < 0)
      r.Fail("plan.schedule", "gains must not be negative");
  }
  return p;
}

Json OptionalNumber(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

std::optional<double> ReadOptionalNumber(const JsonReader& r, const Json& doc, const char* key) {
  const Json* v = r.Optional(doc, key);
  if (!v || v->is_null()) return std::nullopt;
  return r.Number(*v, key);
}

// the text of a document; a string that is not UTF-8 (a device string or notes from the command
// line) is an InputError, not nlohmann's type_error
std::string Dump(const Json& doc, const char* what) {
  try {
    return doc.dump(1) + "\n";
  } catch (const Json::type_error&) {
    throw InputError(std::string("cannot store the ") + what + ": a text in it is not valid UTF-8");
  }
}

// "trial_007" for index 6 (1-based in file names, as people count trials)
std::string TrialStem(int index) {
  char stem[32];
  std::snprintf(stem, sizeof stem, "trial_%03d", index + 1);
  return stem;
}

}  // namespace


TraineeStore::TraineeStore(std::string root) : root_(std::move(root)) {}

// every path below is checked to stay in the workspace (core/confined_path.h)
std::string TraineeStore::TraineeDir(const std::string& name) const {
  ValidateName(name, "trainee");
  return ConfinedPath(root_, Join(Join(root_, "trainees"), name));
}

std::string TraineeStore::SessionDir(const std::string& trainee, const std::string& id) const {
  ValidateName(id, "session");
  return ConfinedPath(root_, Join(SessionsDir(trainee), id));
}

std::string TraineeStore::SessionsDir(const std::string& trainee) const {
  return ConfinedPath(root_, Join(TraineeDir(trainee), "sessions"));
}

std::string TraineeStore::File(const std::string& dir, const std::string& name) const {
  return ConfinedPath(root_, Join(dir, name));
}

std::vector<std::string> TraineeStore::TraineeNames(std::vector<std::string>* problems) const {
  std::vector<std::string> names;
  const fs::path folder = fs::path(root_) / "trainees";
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return names;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind('.', 0) == 0) continue;  // a trainee being created (see CreateTrainee)
    try {
      ValidateName(name, "trainee");
      LoadTrainee(name);
      names.push_back(name);
    } catch (const InputError& e) {
      if (problems) problems->push_back(e.what());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

bool TraineeStore::HasTrainee(const std::string& name) const {
  std::error_code ec;
  return fs::exists(File(TraineeDir(name), "profile.json"), ec);
}

TraineeProfile TraineeStore::CreateTrainee(const std::string& name, const std::string& notes) {
  if (HasTrainee(name)) throw InputError("trainee '" + name + "' already exists in " + Join(root_, "trainees"));
  TraineeProfile p{name, UtcNow(), notes};
  const std::string dir = TraineeDir(name);
  const std::string profile_json = TraineeProfileToJson(p);  // a text that cannot be stored fails before any folder
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    // the folder exists without a profile (made by Workspace::CreateTrainee): complete it in place
    MakeFolder(SessionsDir(name));
    WriteFileAtomic(File(dir, "profile.json"), profile_json);
    return p;
  }
  // built aside and renamed into place, so a crash never leaves a trainee without a profile
  const fs::path parent = fs::path(dir).parent_path();
  MakeFolder(parent.string());
  RemoveStaleStagingFolders(parent);
  const fs::path staging = parent / StagingName(name);
  fs::remove_all(staging, ec);
  try {
    MakeFolder(File(staging.string(), "sessions"));
    WriteFileAtomic(File(staging.string(), "profile.json"), profile_json);
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  PublishFolder(staging, dir);
  return p;
}

TraineeProfile TraineeStore::LoadTrainee(const std::string& name) const {
  const std::string path = File(TraineeDir(name), "profile.json");
  return ParseTraineeProfile(ReadFileLimited(path, kMaxJsonBytes), path, name);
}

TraineeProfile TraineeStore::EnsureTrainee(const std::string& name) {
  return HasTrainee(name) ? LoadTrainee(name) : CreateTrainee(name);
}

void TraineeStore::WriteSessionFile(const SessionRecord& s) const { WriteSessionFile(s, SessionDir(s.trainee, s.id)); }

void TraineeStore::WriteSessionFile(const SessionRecord& s, const std::string& folder) const {
  WriteFileAtomic(File(folder, "session.json"), SessionRecordToJson(s));
}

SessionRecord TraineeStore::ReadSessionFile(const std::string& trainee, const std::string& id) const {
  const std::string path = File(SessionDir(trainee, id), "session.json");
  return ParseSessionRecord(ReadFileLimited(path, kMaxJsonBytes), path, trainee, id);
}

SessionRecord TraineeStore::CreateSession(const std::string& trainee, const SessionPlan& plan, const SkillModel& model) {
  ValidateName(plan.skill, "skill");
  if (plan.trials < 1) throw InputError("a session needs at least one trial (trials = " + std::to_string(plan.trials) + ")");
  EnsureTrainee(trainee);
  // the next free number: one more than the highest taken, so a deleted session never recurs
  int number = 1;
  std::error_code ec;
  const fs::path sessions = SessionsDir(trainee);
  if (fs::is_directory(sessions, ec)) {
    for (const auto& entry : fs::directory_iterator(sessions, ec)) {
      const std::string name = entry.path().filename().string();
      int n = 0;
      if (std::sscanf(name.c_str(), "%d-", &n) == 1) number = std::max(number, n + 1);
    }
  }
  char prefix[16];
  std::snprintf(prefix, sizeof prefix, "%04d-", number);
  SessionRecord s;
  s.id = std::string(prefix) + plan.skill + "-" + SessionPhaseName(plan.phase) + "-" + SessionConditionName(plan.condition);
  if (s.id.size() > 64) s.id = s.id.substr(0, 64);
  s.trainee = trainee;
  s.plan = plan;
  s.started_utc = UtcNow();
  // model.json and session.json are written into a hidden folder that is then renamed into place:
  // a crash never leaves a session folder without them (listings would report it forever)
  const fs::path final_dir = SessionDir(trainee, s.id);
  RemoveStaleStagingFolders(sessions);
  const fs::path staging = sessions / StagingName(s.id);
  fs::remove_all(staging, ec);
  try {
    MakeFolder(staging.string());
    SaveSkillModel((staging / "model.json").string(), model);
    WriteSessionFile(s, staging.string());
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  if (fs::exists(final_dir, ec)) {
    fs::remove_all(staging, ec);
    throw InputError(final_dir.string() + ": a session of that id exists already (another program is creating sessions?)");
  }
  PublishFolder(staging, final_dir);
  return s;
}

SessionRecord TraineeStore::LoadSession(const std::string& trainee, const std::string& id) const {
  SessionRecord s = ReadSessionFile(trainee, id);
  const fs::path dir = SessionDir(trainee, id);
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("trial_", 0) == 0 && entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    try {
      TrialRecord t = ParseTrialRecord(ReadFileLimited(File(dir, f.filename().string()), kMaxJsonBytes), f.string());
      if (f.stem().string() != TrialStem(t.index))
        throw InputError(f.string() + ": index: is " + std::to_string(t.index) + " but the file name says otherwise");
      if (t.index >= s.plan.trials)
        throw InputError(f.string() + ": index: " + std::to_string(t.index) + " is beyond the plan's " +
                         std::to_string(s.plan.trials) + " trials");
      s.trials.push_back(std::move(t));
    } catch (const InputError& e) {
      s.problems.push_back(std::string(e.what()) + " (trial skipped)");
    }
  }
  std::sort(s.trials.begin(), s.trials.end(), [](const TrialRecord& a, const TrialRecord& b) { return a.index < b.index; });
  // every planned trial stored is a complete session even when the process died before it could
  // mark it so (FinishSession comes after the last trial)
  if (!s.trials.empty() && s.next_trial() >= s.plan.trials) s.complete = true;
  return s;
}

SkillModel TraineeStore::LoadSessionModel(const std::string& trainee, const std::string& id) const {
  return LoadSkillModel(File(SessionDir(trainee, id), "model.json"));
}

std::vector<SessionSummary> TraineeStore::ListSessions(const std::string& trainee, std::vector<std::string>* problems) const {
  std::vector<SessionSummary> list;
  const fs::path sessions = SessionsDir(trainee);
  std::error_code ec;
  if (!fs::is_directory(sessions, ec)) return list;
  std::vector<std::string> ids;
  // hidden folders are sessions being created (or left by a crash while creating): not sessions yet
  for (const auto& entry : fs::directory_iterator(sessions, ec))
    if (entry.is_directory() && entry.path().filename().string().rfind('.', 0) != 0)
      ids.push_back(entry.path().filename().string());
  std::sort(ids.begin(), ids.end());
  for (const std::string& id : ids) {
    try {
      const SessionRecord s = LoadSession(trainee, id);
      if (problems)
        for (const auto& p : s.problems) problems->push_back(p);
      list.push_back({s.id, s.plan, s.started_utc, s.complete, static_cast<int>(s.trials.size())});
    } catch (const InputError& e) {
      if (problems) problems->push_back(std::string(e.what()) + " (session skipped)");
    }
  }
  return list;
}

std::string TraineeStore::FindResumable(const std::string& trainee, const SessionPlan& plan) const {
  const std::vector<SessionSummary> list = ListSessions(trainee);
  for (auto it = list.rbegin(); it != list.rend(); ++it) {
    const SessionPlan& p = it->plan;
    if (p.skill == plan.skill && p.condition == plan.condition && p.phase == plan.phase && !it->complete) {
      const SessionRecord s = LoadSession(trainee, it->id);
      if (s.resumable()) return it->id;
    }
  }
  return {};
}

TrialRecord TraineeStore::AppendTrial(const std::string& trainee, const std::string& id, TrialRecord record,
                               const Demonstration& trajectory) {
  HST_ASSERT(trajectory.values.cols() == 3 && "a trial trajectory has x, y, z");
  const std::string dir = SessionDir(trainee, id);
  const std::string stem = TrialStem(record.index);
  DemoSet set;
  set.input_name = "t";
  set.channels = {"x", "y", "z"};
  set.demos.push_back(trajectory);
  CsvWriteOptions csv;
  csv.demo_column = false;
  WriteDemoSetCsv(File(dir, stem + ".csv"), set, csv);
  record.samples = trajectory.samples();
  record.samples_file = stem + ".csv";
  WriteFileAtomic(File(dir, stem + ".json"), TrialRecordToJson(record));
  return record;
}

Demonstration TraineeStore::LoadTrialTrajectory(const std::string& trainee, const std::string& id,
                                                const TrialRecord& trial) const {
  ValidateName(trial.samples_file, "trial file");
  CsvReadOptions options;
  options.input_column = "t";
  options.channels = {"x", "y", "z"};
  const DemoSet set = ReadDemoSet(File(SessionDir(trainee, id), trial.samples_file), options);
  return set.demos.front();
}

void TraineeStore::FinishSession(const std::string& trainee, const std::string& id) {
  SessionRecord s = ReadSessionFile(trainee, id);
  s.complete = true;
  WriteSessionFile(s);
}

std::string TrialRecordToJson(const TrialRecord& t) {
  const TrialScore& s = t.score;
  const Json doc = {{"schema_version", kSchemaVersion},
                    {"kind", "trainee-trial"},
                    {"index", t.index},
                    {"finished_utc", t.finished_utc},
                    {"gain", t.gain},
                    {"assist", t.assist},
                    {"loglik", s.loglik},
                    {"loglik_mean", s.loglik_mean},
                    {"n", s.n},
                    {"rmse", s.rmse},
                    {"dtw", s.dtw},
                    {"dtw_cost", s.dtw_cost},
                    {"dtw_path_length", s.dtw_path_length},
                    {"duration", s.duration},
                    {"duration_error", OptionalNumber(s.duration_error)},
                    {"expected_loglik_mean", OptionalNumber(t.expected_loglik_mean)},
                    {"guidance_error_m", OptionalNumber(t.guidance_error_m)},
                    {"samples", t.samples},
                    {"samples_file", t.samples_file}};
  return Dump(doc, "trial record");
}

std::string TraineeProfileToJson(const TraineeProfile& p) {
  const Json doc = {{"schema_version", kSchemaVersion}, {"kind", "trainee"}, {"name", p.name},
                    {"created_utc", p.created_utc},     {"notes", p.notes}};
  return Dump(doc, "trainee profile");
}

TraineeProfile ParseTraineeProfile(std::string_view json_text, const std::string& source_name,
                                   const std::string& folder_name) {
  const JsonReader r{source_name};
  const Json doc = ParseDocument(json_text, "trainee", r);
  TraineeProfile p;
  p.name = r.String(r.Member(doc, "name", ""), "name");
  if (p.name != folder_name) r.Fail("name", "is '" + p.name + "' but the folder is '" + folder_name + "'");
  if (const Json* v = r.Optional(doc, "created_utc")) p.created_utc = r.String(*v, "created_utc");
  if (const Json* v = r.Optional(doc, "notes")) p.notes = r.String(*v, "notes");
  return p;
}

std::string SessionRecordToJson(const SessionRecord& s) {
  const Json doc = {{"schema_version", kSchemaVersion}, {"kind", "trainee-session"}, {"id", s.id},
                    {"trainee", s.trainee},            {"started_utc", s.started_utc}, {"complete", s.complete},
                    {"plan", PlanToJson(s.plan)}};
  return Dump(doc, "session");
}

SessionRecord ParseSessionRecord(std::string_view json_text, const std::string& source_name, const std::string& trainee,
                                 const std::string& folder_id) {
  const JsonReader r{source_name};
  const Json doc = ParseDocument(json_text, "trainee-session", r);
  SessionRecord s;
  s.id = r.String(r.Member(doc, "id", ""), "id");
  if (s.id != folder_id) r.Fail("id", "is '" + s.id + "' but the folder is '" + folder_id + "'");
  s.trainee = trainee;
  if (const Json* v = r.Optional(doc, "started_utc")) s.started_utc = r.String(*v, "started_utc");
  s.complete = r.Boolean(r.Member(doc, "complete", ""), "complete");
  s.plan = PlanFromJson(r, r.Member(doc, "plan", ""));
  return s;
}

TrialRecord ParseTrialRecord(const std::string& json_text, const std::string& source_name) {
  const JsonReader r{source_name};
  const Json doc = r.Parse(json_text);
  r.Object(doc, "");
  const long version = r.Integer(r.Member(doc, "schema_version", ""), "schema_version", 1, 1000000);
  if (version > kSchemaVersion) r.Fail("schema_version", "is newer than this program reads");
  if (r.String(r.Member(doc, "kind", ""), "kind") != "trainee-trial") r.Fail("kind", "expected 'trainee-trial'");
  TrialRecord t;
  t.index = static_cast<int>(r.Integer(r.Member(doc, "index", ""), "index", 0, 99999));
  if (const Json* v = r.Optional(doc, "finished_utc")) t.finished_utc = r.String(*v, "finished_utc");
  t.gain = r.Number(r.Member(doc, "gain", ""), "gain");
  if (const Json* v = r.Optional(doc, "assist")) t.assist = r.Boolean(*v, "assist");
  TrialScore& s = t.score;
  s.loglik = r.Number(r.Member(doc, "loglik", ""), "loglik");
  s.loglik_mean = r.Number(r.Member(doc, "loglik_mean", ""), "loglik_mean");
  s.n = static_cast<int>(r.Integer(r.Member(doc, "n", ""), "n", 0, 1 << 30));
  s.rmse = r.Number(r.Member(doc, "rmse", ""), "rmse");
  s.dtw = r.Number(r.Member(doc, "dtw", ""), "dtw");
  if (const Json* v = r.Optional(doc, "dtw_cost")) s.dtw_cost = r.Number(*v, "dtw_cost");
  if (const Json* v = r.Optional(doc, "dtw_path_length"))
    s.dtw_path_length = static_cast<int>(r.Integer(*v, "dtw_path_length", 0, 1 << 30));
  s.duration = r.Number(r.Member(doc, "duration", ""), "duration");
  s.duration_error = ReadOptionalNumber(r, doc, "duration_error");
  t.expected_loglik_mean = ReadOptionalNumber(r, doc, "expected_loglik_mean");
  t.guidance_error_m = ReadOptionalNumber(r, doc, "guidance_error_m");
  t.samples = static_cast<int>(r.Integer(r.Member(doc, "samples", ""), "samples", 0, 1 << 30));
  t.samples_file = r.String(r.Member(doc, "samples_file", ""), "samples_file");
  try {
    ValidateName(t.samples_file, "trial file");
  } catch (const InputError& e) {
    r.Fail("samples_file", e.what());
  }
  return t;
}

}  // namespace hst::core
