// The hand-spinning screen's state and intents (issue 6), and the seam to the simulation.
//
// The simulation (MuJoCo, aruco) lives in devices/spinning and must not reach ui/, so the panel
// only reads results as plain core structs and asks for work through SpinIntents. A SpinService,
// implemented in app/ over devices/spinning, runs the jobs off the UI thread; App::Frame hands it
// the requested job after the frame's intents are applied and lets it copy progress and results
// into SpinState before the next frame is drawn.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "core/hand_geometry.h"
#include "core/model_selection.h"
#include "core/spin_session.h"

namespace hst::ui {

// what the user can ask the simulation to do; each job first runs what it needs and is missing
// (a fit records demonstrations first, a catch learns T_a first)
enum class SpinJob {
  kRecordDemos,  // M demonstrations by the scripted expert (kinesthetic teaching)
  kFit,          // learn the profiles three ways, K by the chosen criterion or fixed
  kRun,          // reproduce the chosen profile (PD + J^T F_d), spin without catching
  kIlc,          // learn the catch delay T_a by ILC with the chosen profile
  kCatch,        // spin and catch at phi_d with the learned T_a
  kGaiting,      // finger gaiting to phi_d (the baseline)
  kStudy,        // the thesis' whole comparison: Tables 4.1, 5.1, 5.2 and Fig. 5.2
};
// "demos", "fit", "run", "ilc", "catch", "gaiting", "study"
const char* SpinJobName(SpinJob job);

// the three learners, in the order core::LearnSpinProfiles returns them
constexpr const char* kSpinMethods[] = {"GMM/GMR", "GMM+DTW/GMR", "HMM/GMRa"};
constexpr int kSpinMethodCount = 3;

enum class SpinTab { kProfiles, kTrial, kResults };

// clang-format off
struct SpinSettings {
  int method = 2;                            // index into kSpinMethods (HMM/GMRa spins fastest)
  int K = 0;                                 // components / states; 0 = chosen by `criterion`
  core::SelectionMethod criterion = core::SelectionMethod::kBicLambda;  // aic, bic, caic, bic-lambda
  int demos = 4;                             // M
  double target_deg = 120.0;                 // phi_d of catch and gaiting
  int trials = 10;                           // study: trials per profile and per target
  std::uint64_t seed = 1;
};

// the latest single trial, for the disk-angle plot and the hand drawing
struct SpinTrial {
  std::string title;                         // e.g. "catch at 120° with HMM/GMRa"
  SpinJob job = SpinJob::kRun;
  core::TrialTrace trace;                    // 1 kHz
  core::TrialOutcome outcome;
  double delay_s = 0.0;                      // T_a used (catch)
};

struct SpinState {
  SpinSettings settings;
  SpinTab tab = SpinTab::kProfiles;
  bool service_available = false;            // a simulation is attached (set by the service)
  core::HandGeometry hand;                   // the model's geometry, for the drawing
  std::shared_ptr<const core::SpinSession> session;  // demos, profiles, tables; nullptr = none yet
  std::shared_ptr<const SpinTrial> trial;    // the latest trial; nullptr = none yet
  std::optional<SpinJob> running;            // the job in progress
  std::string stage;                         // what it is doing now
  int done = 0, total = 0;                   // progress within the stage
  std::string error;                         // why the last job failed; empty = it did not
  long results = 0;                          // bumped whenever new results arrive
};

struct SpinIntents {
  std::optional<SpinJob> run;                // start this job (ignored while one runs)
  std::optional<int> method;
  std::optional<int> K;
  std::optional<core::SelectionMethod> criterion;
  std::optional<int> demos;
  std::optional<double> target_deg;
  std::optional<int> trials;
  std::optional<SpinTab> tab;
};
// clang-format on

// take every request of other that is set
void MergeSpinIntents(const SpinIntents& other, SpinIntents* into);
// the settings and tab after the intents (jobs are the service's business)
void ApplySpinIntents(const SpinIntents& intents, SpinState* state);

// runs the jobs; implemented by the host (app/spin_service.h)
class SpinService {
 public:
  virtual ~SpinService() = default;
  // start `job` with `settings`; the service ignores it while another job runs
  virtual void Submit(SpinJob job, const SpinSettings& settings) = 0;
  // copy progress and any finished results into the state (UI thread, between frames)
  virtual void Update(SpinState* state) = 0;
};

}  // namespace hst::ui
