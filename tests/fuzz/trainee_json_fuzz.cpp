// Trainee files (core/trainee_store.h): profile.json, session.json and trial_NNN.json. Any bytes,
// given to each of the three parsers, either parse into a record that keeps the store's
// invariants and whose own JSON text parses back to the same text, or give an InputError naming
// the file.
#include <string>

#include "core/trainee_store.h"
#include "core/workspace.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

using namespace hst;

// the folder names the parsers check the files against (the seeds use them)
constexpr const char* kTrainee = "ann";
constexpr const char* kSessionId = "0001-figure-eight-training-eyes-open";

// parse `text`; on success check `valid` and that the record's JSON is a fixed point of parse + write
template <typename Parse, typename Write, typename Valid>
void Check(const std::string& text, const char* kind, Parse parse, Write write, Valid valid) {
  decltype(parse(text)) record;
  try {
    record = parse(text);
  } catch (const core::InputError& e) {
    fuzz::CheckRejection(e);
    return;
  }
  valid(record);
  const std::string json = write(record);
  try {
    fuzz::Check(write(parse(json)) == json, "a record's JSON changes on reload");
  } catch (const core::InputError& e) {
    fuzz::Fail(std::string("a parsed ") + kind + "'s own JSON does not reload: " + e.what());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(fuzz::AsText(data, size));
  Check(
      text, "profile", [](const std::string& t) { return core::ParseTraineeProfile(t, fuzz::kSourceName, kTrainee); },
      core::TraineeProfileToJson,
      [](const core::TraineeProfile& p) { fuzz::Check(p.name == kTrainee, "a profile names another folder"); });
  Check(
      text, "session",
      [](const std::string& t) { return core::ParseSessionRecord(t, fuzz::kSourceName, kTrainee, kSessionId); },
      core::SessionRecordToJson,
      [](const core::SessionRecord& s) {
        fuzz::Check(s.id == kSessionId && s.trainee == kTrainee, "a session names another folder");
        fuzz::Check(!core::NameProblem(s.plan.skill), "a session's skill is not a valid name");
        fuzz::Check(s.plan.trials >= 1, "a session plans no trials");
        fuzz::Check(s.trials.empty(), "session.json holds trials");
      });
  Check(
      text, "trial", [](const std::string& t) { return core::ParseTrialRecord(t, fuzz::kSourceName); },
      core::TrialRecordToJson,
      [](const core::TrialRecord& t) {
        fuzz::Check(t.index >= 0, "a trial has a negative index");
        fuzz::Check(!core::NameProblem(t.samples_file), "a trial's samples file is not a valid name (a path?)");
      });
  return 0;
}
