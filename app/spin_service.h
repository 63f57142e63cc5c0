// The hand-spinning simulation behind the panel: ui::SpinService over devices/spinning (MuJoCo,
// the scripted expert, the learners, catching, ILC, finger gaiting). Jobs run one at a time on a
// worker thread so the UI keeps drawing; results reach the panel as plain core structs through
// Update(). Compiled into both UI executables (the window app and the headless CLI).
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "ui/spin_state.h"

namespace hst::spin {
class SpinModel;
}

namespace hst::app {

class SimulatedSpinService final : public ui::SpinService {
 public:
  // loads the MJCF; when that fails the service reports itself unavailable with the reason
  explicit SimulatedSpinService(const std::string& model_path);
  SimulatedSpinService();  // the bundled model
  ~SimulatedSpinService() override;  // cancels a running job and waits for it
  SimulatedSpinService(const SimulatedSpinService&) = delete;
  SimulatedSpinService& operator=(const SimulatedSpinService&) = delete;

  void Submit(ui::SpinJob job, const ui::SpinSettings& settings) override;
  void Update(ui::SpinState* state) override;

  // true while a job runs (for tests that wait without a UI)
  bool busy() const;

 private:
  void Run(ui::SpinJob job, ui::SpinSettings settings);
  void Report(const std::string& stage, int done, int total);

  std::unique_ptr<spin::SpinModel> model_;   // used by the worker only, one job at a time
  std::string load_error_;
  std::thread worker_;
  std::atomic<bool> cancel_{false};

  mutable std::mutex mutex_;                 // guards everything below
  bool busy_ = false;
  bool finished_ = false;                    // a job ended since the last Update
  std::string stage_;
  int done_ = 0, total_ = 0;
  std::string error_;
  std::shared_ptr<const core::SpinSession> session_;
  std::shared_ptr<const ui::SpinTrial> trial_;
  // what the session's profiles were learned with (a change refits before a trial)
  int fitted_K_ = -1;
  core::SelectionMethod fitted_criterion_ = core::SelectionMethod::kBicLambda;
};

}  // namespace hst::app
