#include "ui/fit_job.h"

#include <chrono>
#include <exception>

#include "core/error.h"

namespace hst::ui {

namespace {

const char* StageTitle(const std::string& stage) {
  if (stage == "sweep") return "BIC sweep";
  if (stage == "incremental") return "Incremental k-means";
  return "Selecting K";
}

}  // namespace

FitJob::FitJob(core::DemoSet demos, core::SkillTrainingOptions options) {
  progress_.text = "Preparing the demonstrations";
  worker_ = std::thread([this, d = std::move(demos), o = std::move(options)]() mutable { Run(std::move(d), std::move(o)); });
}

FitJob::~FitJob() {
  Cancel();
  if (worker_.joinable()) worker_.join();
}

FitProgress FitJob::progress() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return progress_;
}

FitOutcome FitJob::Take() {
  if (!done()) return {std::nullopt, "the fit is still running", false, 0.0};
  std::lock_guard<std::mutex> lock(mutex_);
  return std::move(outcome_);
}

void FitJob::Run(core::DemoSet demos, core::SkillTrainingOptions options) {
  const auto start = std::chrono::steady_clock::now();
  options.selection.progress = [this](const core::SelectionProgress& p) {
    std::lock_guard<std::mutex> lock(mutex_);
    progress_.text = std::string(StageTitle(p.stage)) + ": K " + std::to_string(p.done) + " of " +
                     std::to_string(p.total);
    progress_.fraction = p.total > 0 ? static_cast<double>(p.done) / p.total : 0.0;
    return !cancel_.load(std::memory_order_relaxed);
  };
  FitOutcome outcome;
  try {
    core::SkillTrainingResult result = core::TrainSkill(demos, options);
    if (cancel_.load(std::memory_order_relaxed) || (result.selection && result.selection->cancelled))
      outcome.cancelled = true;
    else
      outcome.result = std::move(result);
  } catch (const core::InputError& e) {
    outcome.error = e.what();
  } catch (const std::exception& e) {
    // the worker must never take the app down; the UI shows this as a failed fit
    outcome.error = std::string("internal error: ") + e.what();
  }
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    outcome_ = std::move(outcome);
    progress_.fraction = 1.0;
  }
  done_.store(true, std::memory_order_release);
}

}  // namespace hst::ui
