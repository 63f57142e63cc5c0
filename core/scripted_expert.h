// The scripted expert: what a kinesthetic teacher does with the hand (thesis ch. 3.1), as a
// planned reference motion with demonstration-to-demonstration variability.
//
// The plan is a disk angle psi(t) and a tip radius rho(t); each fingertip follows psi through the
// no-slip rolling relation (core/hand_geometry.h), and the joint angles come from inverse
// kinematics. Phases (docs/spinning.md): hold, grasp, squeeze (normal force through J^T F_d),
// minimum-jerk wind-up to about -29 deg with the tangential feed-forward I psi''/(2R), pause, an
// impulsive speed ramp to ~213 deg/s, release (open 15 mm while keeping rim speed), and a quintic
// return from the moving state to the catch-ready pose.
#pragma once

#include "core/hand_geometry.h"
#include "core/spin_params.h"
#include "core/spin_random.h"
#include "core/spin_reference.h"

namespace hst::core {

// clang-format off
// how one demonstration differs from the nominal motion
struct ExpertStyle {
  double windup_deg = -29.0;             // wind-up disk angle
  double spin_speed_deg_per_s = 213.0;   // speed at the end of the ramp
  double spin_shift_s = 0.0;             // spin (and everything after it) starts this much later
  double windup_duration_scale = 1.0;    // pre-motion duration factor
  double spin_duration_scale = 1.0;      // speed-ramp duration factor
  double squeeze_N = 12.0;               // normal force per tip
};
// clang-format on

ExpertStyle NominalExpertStyle(const SpinParams& params);
// one demonstration's style drawn from params.demo_variability
ExpertStyle DrawExpertStyle(const SpinParams& params, SpinRandom& rng);

// the phase times of a demonstration in this style
SpinTimeline ExpertTimeline(const SpinParams& params, const ExpertStyle& style);

// the teacher's intended motion over the demonstration window at the control rate
ReferenceProfile PlanExpertMotion(const HandGeometry& hand, const SpinParams& params,
                                  const ExpertStyle& style);

// the open pose (tips clear of the rim on the horizontal line) and the catch-ready pose (turned
// catch_offset_deg ccw), shared with finger gaiting and the catch
HandJoints OpenPose(const HandGeometry& hand, const SpinParams& params);
HandJoints CatchReadyPose(const HandGeometry& hand, const SpinParams& params);

}  // namespace hst::core
