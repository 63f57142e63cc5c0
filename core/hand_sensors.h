// One 1 kHz sample of what the hand's own sensors report: the only input of its controller.
#pragma once

#include <Eigen/Core>

#include "core/hand_geometry.h"

namespace hst::core {

// clang-format off
struct HandSensors {
  double t_s = 0.0;                                  // controller clock
  HandJoints q_rad = HandJoints::Zero();             // joint encoders
  HandJoints qdot_rad_per_s = HandJoints::Zero();    // joint rates
  double touch_N[2] = {0.0, 0.0};                    // tip touch sensors (normal force sum)
  Eigen::Vector2d tip_force_W_N[2] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
                                                     // force each tip applies on the disk, world
};

// clang-format on

}  // namespace hst::core
