// A trainee's history: every stored trial of every session (per skill, phase and condition), its
// CSV export, and the paper's comparison of the conditions: the relative difference of the mean
// log-likelihoods, eyes-open against eyes-closed (Sec. IV.C: "about 57% better").
#pragma once

#include <string>
#include <vector>

#include "core/trainee_session.h"
#include "core/trainee_store.h"

namespace hst::core {

// clang-format off
struct HistoryRow {
  std::string session;                   // session id
  std::string skill;
  SessionCondition condition = SessionCondition::kEyesOpen;
  SessionPhase phase = SessionPhase::kTraining;
  std::string started_utc;               // of the session
  TrialRecord trial;
};

struct TraineeHistory {
  std::string trainee;
  std::vector<HistoryRow> rows;          // sessions oldest first, trials in order
  std::vector<std::string> problems;     // unreadable sessions or trials (skipped)
};

struct ConditionComparison {
  std::string skill;
  SessionPhase phase = SessionPhase::kTraining;
  double eyes_open_mean = 0.0;           // mean per-point log-likelihood over the eyes-open trials
  double eyes_closed_mean = 0.0;
  int eyes_open_trials = 0;
  int eyes_closed_trials = 0;
  double relative_difference = 0.0;      // RelativeDifference(eyes_open_mean, eyes_closed_mean)
};
// clang-format on

// every stored trial of the trainee (only skill `skill` when not empty)
TraineeHistory LoadTraineeHistory(const TraineeStore& store, const std::string& trainee, const std::string& skill = "");

// CSV with a header: trainee,session,skill,phase,condition,trial,loglik_mean,expected_loglik_mean,
// loglik,rmse_m,dtw_m,duration_s,duration_error_s,gain,assist,guidance_error_m,samples_file
std::string HistoryCsv(const TraineeHistory& history);

// (open - closed) / |closed|: how much higher the eyes-open mean log-likelihood is, as a fraction
// of the eyes-closed one's size; positive = eyes-open better. 0 when closed is 0.
double RelativeDifference(double eyes_open, double eyes_closed);

// for each skill and phase with trials in both conditions, the comparison
std::vector<ConditionComparison> CompareConditions(const TraineeHistory& history);

}  // namespace hst::core
