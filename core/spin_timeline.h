// Reading the phases of a spinning motion off its own signals, so a profile learned from any
// recording (not only the scripted expert's) knows when its release and return happen: the
// catch trigger fits frames from the release on and is armed once the fingers are back.
//   grasp start    the fingers start to move
//   squeeze        mean normal force rises through 10% / 90% of its peak
//   wind-up        the tangential force pushes counter-clockwise (below -0.2 N)
//   spin           the tangential force rises through 10% of its clockwise peak
//   release        after that peak, the normal force falls through 50% / 10% of its peak
//   return end     after the release, every joint rate stays below 0.05 rad/s
#pragma once

#include <Eigen/Core>

#include "core/spin_params.h"

namespace hst::core {

// t (T), joint angles q (T x 4), tip forces f = fn1 ft1 fn2 ft2 (T x 4); throws InputError when
// the signals show no squeeze and spin
SpinTimeline EstimateSpinTimeline(const Eigen::VectorXd& t_s, const Eigen::MatrixXd& q_rad,
                                  const Eigen::MatrixXd& f_N);

}  // namespace hst::core
