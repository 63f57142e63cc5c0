// The thesis' whole experiment in one call (issue 6 §3): demonstrations, learned profiles,
// Table 4.1 (spinning without catching), the ILC of T_a (Fig. 5.2), Table 5.1 (catching at
// 90/120/180 deg) and Table 5.2 (finger gaiting), filling a plain core::SpinSession.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/spin_profiles.h"
#include "core/spin_session.h"
#include "devices/spinning/spin_experiment.h"

namespace hst::spin {

// clang-format off
struct StudyOptions {
  core::SpinParams params;
  std::uint64_t seed = 1;
  int demos = 4;                               // M
  int trials = 10;                             // per profile and per target (thesis: 10)
  std::vector<double> targets_deg{90, 120, 180};
  core::SpinLearnOptions learn;                // learners and their component count
  // stage name, units done, units in the stage (called after each trial)
  std::function<void(const std::string&, int, int)> progress;
};
// clang-format on

// the thesis' published numbers, set on the session's rows
void AttachThesisNumbers(core::SpinSession* session);

// record, learn, run every table; `vision` is the camera for catching and gaiting
void RunStudy(SpinModel& model, VisionBackend& vision, const StudyOptions& options,
              core::SpinSession* session);

// the steps of RunStudy, for the CLI's single subcommands
void RecordSessionDemos(SpinModel& model, const StudyOptions& options, core::SpinSession* session);
void LearnSessionProfiles(const StudyOptions& options, core::SpinSession* session);
void RunSpinTable(SpinModel& model, const StudyOptions& options, core::SpinSession* session);
void RunCatchTables(SpinModel& model, VisionBackend& vision, const StudyOptions& options,
                    core::SpinSession* session);

// the learned profile with the largest median angle in Table 4.1; nullptr without profiles
const core::LearnedProfile* FastestProfile(const core::SpinSession& session);
// the motion the thesis catches with: the learned profile with the largest median angle in
// Table 4.1 (its fastest, HMM/GMRa there), or the expert's plan without profiles
SpinMotion CatchMotion(const SpinModel& model, const core::SpinSession& session);

}  // namespace hst::spin
