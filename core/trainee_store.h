// Trainee profiles and their sessions under a workspace root, written as trials happen.
//
//   <root>/trainees/<name>/profile.json                  the profile
//   <root>/trainees/<name>/sessions/<id>/session.json    the plan, start time, complete flag
//   <root>/trainees/<name>/sessions/<id>/model.json      the skill model the trials are scored
//                                                        against (a copy: scores stay comparable
//                                                        when the teacher refits the skill)
//   <root>/trainees/<name>/sessions/<id>/trial_NNN.csv   the recorded trajectory t,x,y,z (s, m)
//   <root>/trainees/<name>/sessions/<id>/trial_NNN.json  its scores; written after the CSV, so a
//                                                        trial exists once its JSON does
// Every write is atomic (core/atomic_file.h): a crash loses at most the trial in progress, and a
// session whose trials fall short of the plan can be resumed. New trainees and sessions are built
// in a hidden folder (".<name>.<pid>.tmp") and renamed into place, so a crash never leaves one
// without its profile or session.json; listings skip hidden folders. Session ids are
// NNNN-<skill>-<phase>-<condition>, numbered per trainee. A file that cannot be read (hostile,
// corrupt, from a newer version) is an InputError naming the file (and line for JSON syntax);
// listings report such sessions and trials in `problems` and skip them instead of failing. No
// path is used that leads out of the workspace through a symbolic link (core/confined_path.h).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/demo_set.h"
#include "core/skill_model.h"
#include "core/trainee_session.h"
#include "core/workspace.h"  // ValidateName: trainee, skill and session names are folder names

namespace hst::core {

// one session in a listing
// clang-format off
struct SessionSummary {
  std::string id;
  SessionPlan plan;
  std::string started_utc;
  bool complete = false;
  int trials_done = 0;                   // readable trials stored
};
// clang-format on

class TraineeStore {
 public:
  // the workspace root; nothing is created until something is written
  explicit TraineeStore(std::string root);
  const std::string& root() const { return root_; }

  // trainee names with a readable profile, sorted; unreadable ones are added to *problems
  std::vector<std::string> TraineeNames(std::vector<std::string>* problems = nullptr) const;
  bool HasTrainee(const std::string& name) const;
  // create trainees/<name>/profile.json; throws InputError when it exists or the name is bad
  TraineeProfile CreateTrainee(const std::string& name, const std::string& notes = "");
  // read a profile; throws InputError naming the file
  TraineeProfile LoadTrainee(const std::string& name) const;
  // the profile, created when missing
  TraineeProfile EnsureTrainee(const std::string& name);

  // start a session: writes session.json and model.json; returns the record (no trials yet)
  SessionRecord CreateSession(const std::string& trainee, const SessionPlan& plan, const SkillModel& model);
  // read a session with every readable trial (unreadable trial files go to problems);
  // throws InputError when session.json itself cannot be read
  SessionRecord LoadSession(const std::string& trainee, const std::string& id) const;
  // the model stored with the session
  SkillModel LoadSessionModel(const std::string& trainee, const std::string& id) const;
  // the trainee's sessions, oldest first; sessions whose session.json is unreadable are skipped
  // and reported in *problems
  std::vector<SessionSummary> ListSessions(const std::string& trainee, std::vector<std::string>* problems = nullptr) const;
  // the newest session with this skill, condition and phase that is not complete and has trials
  // left; empty when there is none
  std::string FindResumable(const std::string& trainee, const SessionPlan& plan) const;

  // store one finished trial: the trajectory (input t in s, channels x,y,z in m) first, then its
  // record; returns the record as stored (samples and samples_file filled in)
  TrialRecord AppendTrial(const std::string& trainee, const std::string& id, TrialRecord record,
                   const Demonstration& trajectory);
  // read a trial's trajectory back
  Demonstration LoadTrialTrajectory(const std::string& trainee, const std::string& id, const TrialRecord& trial) const;
  // mark the session complete (no more trials will be added)
  void FinishSession(const std::string& trainee, const std::string& id);

  std::string TraineeDir(const std::string& name) const;
  std::string SessionDir(const std::string& trainee, const std::string& id) const;

 private:
  std::string SessionsDir(const std::string& trainee) const;
  // dir/name when it stays in the workspace (core/confined_path.h), else InputError
  std::string File(const std::string& dir, const std::string& name) const;
  void WriteSessionFile(const SessionRecord& session) const;
  void WriteSessionFile(const SessionRecord& session, const std::string& folder) const;
  SessionRecord ReadSessionFile(const std::string& trainee, const std::string& id) const;

  std::string root_;
};

// The files' JSON text and the parse back (source_name is used in messages). A profile must name
// the folder it is in (folder_name), a session its folder's id; a session's trials are separate
// files (trial_NNN.json), not part of SessionRecordToJson.
std::string TraineeProfileToJson(const TraineeProfile& profile);
TraineeProfile ParseTraineeProfile(std::string_view json_text, const std::string& source_name,
                                   const std::string& folder_name);
std::string SessionRecordToJson(const SessionRecord& session);
SessionRecord ParseSessionRecord(std::string_view json_text, const std::string& source_name, const std::string& trainee,
                                 const std::string& folder_id);
std::string TrialRecordToJson(const TrialRecord& trial);
TrialRecord ParseTrialRecord(const std::string& json_text, const std::string& source_name);

}  // namespace hst::core
