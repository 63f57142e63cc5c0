// One trial of the hand on the simulated disk: the 1 kHz loop that reads the hand's sensors,
// lets a HandTask choose the references, applies eq. 4.1 and steps MuJoCo, with the camera
// sampled at 12.5 Hz and delivered 80 ms late.
#pragma once

#include <cstdint>
#include <functional>

#include "core/spin_controller.h"
#include "core/spin_params.h"
#include "core/spin_session.h"
#include "devices/spinning/spin_model.h"
#include "devices/spinning/vision_backend.h"

namespace hst::spin {

// clang-format off
struct TrialSetup {
  double max_duration_s = 4.0;          // the trial ends here at the latest
  bool stop_when_settled = true;        // ... or once the task finished and the disk stayed still
  double stop_when_still_after_s = -1;  // ... or, if >= 0, once past this time with the disk still
  std::uint64_t seed = 1;               // world variation, sensor noise, vision noise
  bool vary_world = true;               // draw friction and damping from params.trial_variability
  bool sensor_noise = true;             // encoder and force-sensor noise
  VisionBackend* vision = nullptr;      // the camera; nullptr: none
  double target_deg = 0.0;              // phi_d, for the outcome's error
  bool record_trace = true;             // keep the 1 kHz trace (else only the outcome)
  // called at every control step before the physics step (snapshots for figures); optional
  std::function<void(long step, SpinModel& model)> on_step;
};

struct TrialResult {
  core::TrialTrace trace;
  core::TrialOutcome outcome;
};
// clang-format on

// the physical variation of one trial (seeded); identity when setup.vary_world is false
PhysicsOverrides DrawTrialPhysics(const core::SpinParams& params, const TrialSetup& setup);

// run `task` from the hand at rest at q0 and the disk at rest at 0
TrialResult RunTrial(SpinModel& model, const core::SpinParams& params, core::HandTask& task,
                     const core::HandJoints& q0, const TrialSetup& setup);

}  // namespace hst::spin
