// The experiment's building blocks, each a trial or a series of trials on the simulated hand:
// kinesthetic-teaching demonstrations by the scripted expert, spinning without catching
// (Table 4.1), catching at phi_d (Table 5.1), the iterative learning of T_a (Fig. 5.2) and finger
// gaiting (Table 5.2).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "core/catch_delay_ilc.h"
#include "core/demo_set.h"
#include "core/spin_params.h"
#include "core/spin_reference.h"
#include "devices/spinning/spin_simulator.h"

namespace hst::spin {

// clang-format off
struct DemoRecording {
  core::DemoSet demos;                          // M demos of T samples: t -> core::SpinChannels()
  std::vector<core::SpinTimeline> timelines;    // each demo's phase times
  std::vector<core::TrialOutcome> outcomes;     // what each demo did to the disk
};
// clang-format on

// M demonstrations by the scripted expert: 4 joint angles (rad) then the 4 tip forces (N) in
// the contact frame (normal into the disk, tangential clockwise) at 1 kHz over the window with demo-to-demo style variability (thesis: M = 4,
// T = 3000 at 1 kHz), seeded
DemoRecording RecordDemonstrations(SpinModel& model, const core::SpinParams& params, int M,
                                   std::uint64_t seed);

// a reference for spinning: the expert's nominal plan, or a learned profile; `expert` plays it
// the teacher's way (squeeze only after touch)
struct SpinMotion {
  core::ReferenceProfile reference;
  bool expert = false;
};
SpinMotion ExpertMotionPlan(const SpinModel& model, const core::SpinParams& params);

// spin without catching: the total angle at the end of params.spin_window_s (viscous bearing),
// or where the disk comes to rest (with Coulomb bearing friction)
TrialResult RunSpin(SpinModel& model, const core::SpinParams& params, const SpinMotion& motion,
                    std::uint64_t seed, bool record_trace = true);

// spin, then catch at target_deg with the eq. 5.1 trigger using delay_s as T_a
TrialResult RunCatch(SpinModel& model, const core::SpinParams& params, const SpinMotion& motion,
                     VisionBackend& vision, double target_deg, double delay_s, std::uint64_t seed,
                     bool record_trace = true);

// finger gaiting to target_deg
TrialResult RunGaiting(SpinModel& model, const core::SpinParams& params, VisionBackend& vision,
                       double target_deg, std::uint64_t seed, bool record_trace = true);

// learn T_a by ILC (eq. 5.3, convergent sign) over params.ilc.iterations catches at
// params.ilc.target_deg; `progress(k, n)` after each iteration when given
std::vector<core::IlcIteration> LearnCatchDelay(SpinModel& model, const core::SpinParams& params,
                                                const SpinMotion& motion, VisionBackend& vision,
                                                std::uint64_t seed, double* learned_delay_s,
                                                const std::function<void(int, int)>& progress = {});

}  // namespace hst::spin
