#include "core/trainee_session.h"

#include <ctime>

#include "core/error.h"

namespace hst::core {

const char* SessionConditionName(SessionCondition c) {
  return c == SessionCondition::kEyesOpen ? "eyes-open" : "eyes-closed";
}

const char* SessionPhaseName(SessionPhase p) { return p == SessionPhase::kTraining ? "training" : "playback"; }

const char* ScheduleKindName(ScheduleKind k) {
  switch (k) {
    case ScheduleKind::kConstant: return "constant";
    case ScheduleKind::kFading: return "fading";
    case ScheduleKind::kAssistAsNeeded: return "assist-as-needed";
  }
  return "constant";
}

SessionCondition ParseSessionCondition(const std::string& name) {
  if (name == "eyes-open") return SessionCondition::kEyesOpen;
  if (name == "eyes-closed") return SessionCondition::kEyesClosed;
  throw InputError("unknown condition '" + name + "' (use eyes-open or eyes-closed)");
}

SessionPhase ParseSessionPhase(const std::string& name) {
  if (name == "training") return SessionPhase::kTraining;
  if (name == "playback") return SessionPhase::kPlayback;
  throw InputError("unknown phase '" + name + "' (use training or playback)");
}

ScheduleKind ParseScheduleKind(const std::string& name) {
  if (name == "constant") return ScheduleKind::kConstant;
  if (name == "fading") return ScheduleKind::kFading;
  if (name == "assist-as-needed") return ScheduleKind::kAssistAsNeeded;
  throw InputError("unknown schedule '" + name + "' (use constant, fading or assist-as-needed)");
}

GuidanceOptions GuidanceSchedule::OptionsForTrial(int trial, const GuidanceOptions& base) const {
  GuidanceOptions o = base;
  o.assist = assist;
  o.assist.enabled = kind == ScheduleKind::kAssistAsNeeded;
  o.gain = kind == ScheduleKind::kFading ? fading.GainForTrial(trial) : gain;
  return o;
}

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

}  // namespace hst::core
