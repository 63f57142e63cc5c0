// The paper's whole experiment (Tonggoed & Charoenseang, AIM 2013, Sec. IV) on the simulated
// Falcon, end to end:
//   1. the scripted expert records 5 demonstrations of each of two gestures through the servo
//      loop (resampled to 40 samples for learning)
//   2. Tables I-II: the direction-change estimate of K vs incremental k-means stopped at the
//      direction fits' mean BIC, 5 runs each (K, modelling time, BIC)
//   3. GMR reproduction time (40 steps)
//   4. Sec. IV.B / Fig. 10: the Falcon driven along the reproduction by the PID alone, scored
//   5. Sec. IV.C / Figs. 11-12: seven simulated novices (the seven NoviceHand profiles), each
//      trained and then tested in eyes-open and in eyes-closed sessions (a fresh novice for each
//      condition), with an unguided attempt before any practice as the baseline; every session is
//      stored in a trainee workspace like a real one
// The novices are a stated model (devices/novice_hand.h), not people: what the study shows about
// eyes-open vs eyes-closed is what that model implies, measured through the whole pipeline.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/demo_set.h"
#include "core/reference_trajectory.h"
#include "core/skill_model.h"
#include "core/trainee_session.h"

namespace hst::dev {

// clang-format off
struct PaperStudyOptions {
  std::string assets_dir;                // gestures/ for the scripted expert
  std::string workspace;                 // where the novices' sessions are stored
  std::vector<std::string> gestures{"lift-push-lower-return", "pull-left-right-forward"};  // paper gestures 1, 2
  int demos = 5;                         // per gesture
  int runs = 5;                          // per strategy in Tables I-II
  int training_trials = 5;               // guided trials per novice and condition
  int playback_trials = 3;               // unguided trials after training
  std::uint64_t seed = 2013;
  double countdown_s = 1.0;              // simulated novices need no 3 s countdown
  std::function<void(const std::string&)> progress;  // one line per step, optional
};

struct SelectionRun {
  int run = 0;                           // 1-based
  std::string method;                    // "direction" | "incremental"
  int K = 0;
  double seconds = 0.0;                  // K estimate + EM fit
  double bic = 0.0;
};

struct NoviceResult {
  int novice = 0;                        // 1-based
  std::string profile;
  core::SessionCondition condition = core::SessionCondition::kEyesOpen;
  double before_practice = 0.0;          // loglik_mean of the unguided attempt before any practice
  std::vector<double> training;          // loglik_mean per guided trial
  std::vector<double> playback;          // loglik_mean per unguided trial after training
  double training_mean = 0.0;
  double playback_mean = 0.0;
  double playback_rmse_m = 0.0;          // mean over the playback trials
};

struct GestureStudy {
  std::string gesture;
  double recording_seconds = 0.0;        // mean demo duration as recorded
  std::vector<SelectionRun> runs;        // direction runs, then incremental runs
  double bic_threshold = 0.0;            // mean BIC of the direction runs (incremental's stop)
  core::SkillModel model;                // fitted at the direction estimate's K
  double reproduction_ms = 0.0;          // GMR over 40 steps, mean wall time
  double falcon_loglik_mean = 0.0;       // the Falcon alone along the reproduction (default gains)
  double falcon_paper_gains_loglik_mean = 0.0;  // ... with the paper's gains (N/cm reading)
  double falcon_rms_error_m = 0.0;       // tracking error, default gains
  core::ReferenceTrajectory falcon_reference;  // the GMR reproduction it followed, with its tube (t from 0, s; m)
  core::Demonstration falcon_trajectory; // the grip's path under the PID alone, default gains (t from 0, s; x, y, z, m)
  std::vector<NoviceResult> novices;     // novice x condition
  // the paper's comparison, relative difference of mean log-likelihoods, open vs closed
  double training_open = 0.0, training_closed = 0.0, training_difference = 0.0;
  double playback_open = 0.0, playback_closed = 0.0, playback_difference = 0.0;
  double before_practice_mean = 0.0;     // over every novice and condition
};

struct PaperStudy {
  std::vector<GestureStudy> gestures;
  double seconds = 0.0;
};
// clang-format on

// run everything; throws InputError for missing gestures, runtime_error for device faults
PaperStudy RunPaperStudy(const PaperStudyOptions& options);

}  // namespace hst::dev
