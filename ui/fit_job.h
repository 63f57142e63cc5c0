// One model fit on a worker thread (core/skill_training.h's TrainSkill), so the UI keeps drawing
// and the servo loop keeps running while EM sweeps over K. The UI thread polls progress() and,
// once done(), takes the outcome; Cancel() stops the selection after the current K.
#pragma once

#include <atomic>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "core/demo_set.h"
#include "core/skill_training.h"

namespace hst::ui {

// clang-format off
struct FitProgress {
  std::string text;                          // what is being done: "BIC sweep: K 4 of 12"
  double fraction = 0.0;                     // 0..1 of the selection's values of K
};

struct FitOutcome {
  std::optional<core::SkillTrainingResult> result;  // set when the fit succeeded
  std::string error;                         // why it failed (InputError text), empty when it did not
  bool cancelled = false;                    // stopped by Cancel()
  double seconds = 0.0;                      // wall time, s
};
// clang-format on

class FitJob {
 public:
  // starts the worker at once; demos and options are copied
  FitJob(core::DemoSet demos, core::SkillTrainingOptions options);
  ~FitJob();  // cancels and joins
  FitJob(const FitJob&) = delete;
  FitJob& operator=(const FitJob&) = delete;

  void Cancel() { cancel_.store(true, std::memory_order_relaxed); }
  bool done() const { return done_.load(std::memory_order_acquire); }
  FitProgress progress() const;
  // the outcome, once done() (empty outcome with an error before that)
  FitOutcome Take();

 private:
  void Run(core::DemoSet demos, core::SkillTrainingOptions options);

  std::atomic<bool> cancel_{false};
  std::atomic<bool> done_{false};
  mutable std::mutex mutex_;
  FitProgress progress_;
  FitOutcome outcome_;
  std::thread worker_;
};

}  // namespace hst::ui
