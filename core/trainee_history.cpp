#include "core/trainee_history.h"

#include <cmath>
#include <array>
#include <map>
#include <tuple>

#include "core/csv_io.h"

namespace hst::core {

TraineeHistory LoadTraineeHistory(const TraineeStore& store, const std::string& trainee, const std::string& skill) {
  TraineeHistory h;
  h.trainee = trainee;
  for (const SessionSummary& summary : store.ListSessions(trainee, &h.problems)) {
    if (!skill.empty() && summary.plan.skill != skill) continue;
    const SessionRecord s = store.LoadSession(trainee, summary.id);
    for (const TrialRecord& t : s.trials)
      h.rows.push_back({s.id, s.plan.skill, s.plan.condition, s.plan.phase, s.started_utc, t});
  }
  return h;
}

namespace {

std::string Optional(const std::optional<double>& v) { return v ? FormatNumber(*v) : std::string(); }

}  // namespace

std::string HistoryCsv(const TraineeHistory& history) {
  std::string csv =
      "trainee,session,skill,phase,condition,trial,loglik_mean,expected_loglik_mean,loglik,rmse_m,dtw_m,duration_s,"
      "duration_error_s,gain,assist,guidance_error_m,samples_file\n";
  for (const HistoryRow& r : history.rows) {
    const TrialScore& s = r.trial.score;
    csv += history.trainee + "," + r.session + "," + r.skill + "," + SessionPhaseName(r.phase) + "," +
           SessionConditionName(r.condition) + "," + std::to_string(r.trial.index + 1) + "," + FormatNumber(s.loglik_mean) +
           "," + Optional(r.trial.expected_loglik_mean) + "," + FormatNumber(s.loglik) + "," + FormatNumber(s.rmse) + "," +
           FormatNumber(s.dtw) + "," + FormatNumber(s.duration) + "," + Optional(s.duration_error) + "," +
           FormatNumber(r.trial.gain) + "," + (r.trial.assist ? "1" : "0") + "," + Optional(r.trial.guidance_error_m) + "," +
           r.trial.samples_file + "\n";
  }
  return csv;
}

double RelativeDifference(double eyes_open, double eyes_closed) {
  if (eyes_closed == 0.0) return 0.0;
  return (eyes_open - eyes_closed) / std::abs(eyes_closed);
}

std::vector<ConditionComparison> CompareConditions(const TraineeHistory& history) {
  // (skill, phase) -> sums per condition
  std::map<std::tuple<std::string, int>, std::array<double, 4>> sums;  // open sum, open n, closed sum, closed n
  for (const HistoryRow& r : history.rows) {
    auto& s = sums[{r.skill, static_cast<int>(r.phase)}];
    const int at = r.condition == SessionCondition::kEyesOpen ? 0 : 2;
    s[at] += r.trial.score.loglik_mean;
    s[at + 1] += 1;
  }
  std::vector<ConditionComparison> out;
  for (const auto& [key, s] : sums) {
    if (s[1] == 0 || s[3] == 0) continue;
    ConditionComparison c;
    c.skill = std::get<0>(key);
    c.phase = static_cast<SessionPhase>(std::get<1>(key));
    c.eyes_open_mean = s[0] / s[1];
    c.eyes_closed_mean = s[2] / s[3];
    c.eyes_open_trials = static_cast<int>(s[1]);
    c.eyes_closed_trials = static_cast<int>(s[3]);
    c.relative_difference = RelativeDifference(c.eyes_open_mean, c.eyes_closed_mean);
    out.push_back(c);
  }
  return out;
}

}  // namespace hst::core
