// The catch: close both fingers on the spinning disk and hold it (thesis ch. 5.1, "a simple
// closing command for both fingers"), made robust by what the feasibility model learned:
//   - close in ~0.12 s to 2 mm inside the rim, radially at the catch-ready angles (tips turned
//     ~15 deg ccw from horizontal: at the symmetric pose friction couples through the joint PD
//     into the normal direction and pulls one tip off);
//   - ramp a 10 N squeeze in only after each tip touches;
//   - 70-80 ms after contact freeze that finger's joint targets and raise K_D, or the compliant
//     finger, wound up by the friction drag, throws the disk back.
#pragma once

#include <array>

#include "core/hand_geometry.h"
#include "core/hand_sensors.h"
#include "core/quintic_segment.h"
#include "core/spin_params.h"
#include "core/spin_reference.h"

namespace hst::core {

class CatchPrimitive {
 public:
  // start closing at t0 from the reference the fingers were following (pose and rate: it may
  // still be returning) to the tips at the catch-ready angles, close_depth inside the rim; a
  // quintic that matches the starting rate keeps the torques smooth, so the catch may fire
  // before the return is over
  CatchPrimitive(const HandGeometry& hand, const SpinParams& params, double t0_s,
                 const HandJoints& q_start, const HandJoints& qdot_start);

  HandReference Step(const HandSensors& sensors);
  bool holding() const { return frozen_[0] && frozen_[1]; }
  // first touch of a tip; NaN before
  double contact_time_s(int finger) const { return contact_s_[finger]; }
  double start_time_s() const { return t0_s_; }

 private:
  CatchParams params_;
  double touch_threshold_N_;
  double t0_s_;
  std::array<QuinticSegment, 4> close_;   // per joint, q_start -> q_closed
  double contact_s_[2];
  bool frozen_[2] = {false, false};
  HandJoints q_frozen_ = HandJoints::Zero();
};

}  // namespace hst::core
