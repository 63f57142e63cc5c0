#include "core/spin_reference.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace hst::core {

HandReference ReferenceProfile::At(double t_s) const {
  HST_ASSERT(samples() >= 2 && "a reference profile needs at least two samples");
  HandReference ref;
  const double x = (t_s - t0_s) / dt_s;
  if (x <= 0.0) {
    ref.q_rad = q_rad.row(0).transpose();
    return ref;
  }
  if (x >= samples() - 1) {
    ref.q_rad = q_rad.row(samples() - 1).transpose();
    return ref;
  }
  const int i = static_cast<int>(std::floor(x));
  const double w = x - i;
  ref.q_rad = ((1.0 - w) * q_rad.row(i) + w * q_rad.row(i + 1)).transpose();
  ref.qdot_rad_per_s = ((1.0 - w) * qdot_rad_per_s.row(i) + w * qdot_rad_per_s.row(i + 1)).transpose();
  ref.f_N = ((1.0 - w) * f_N.row(i) + w * f_N.row(i + 1)).transpose();
  return ref;
}

ReferenceProfile MakeReferenceProfile(double t0_s, double dt_s, const Eigen::MatrixXd& q_rad,
                                      const Eigen::MatrixXd& f_N, const SpinTimeline& timeline) {
  HST_ASSERT(q_rad.cols() == 4 && f_N.cols() == 4 && "profiles hold 4 joints and 4 forces");
  HST_ASSERT(q_rad.rows() == f_N.rows() && q_rad.rows() >= 2 && "angles and forces must align");
  HST_ASSERT(dt_s > 0.0 && "the sample period must be positive");
  ReferenceProfile p;
  p.t0_s = t0_s;
  p.dt_s = dt_s;
  p.q_rad = q_rad;
  p.f_N = f_N;
  p.timeline = timeline;
  const Eigen::Index T = q_rad.rows();
  p.qdot_rad_per_s.resize(T, 4);
  p.qdot_rad_per_s.row(0) = (q_rad.row(1) - q_rad.row(0)) / dt_s;
  p.qdot_rad_per_s.row(T - 1) = (q_rad.row(T - 1) - q_rad.row(T - 2)) / dt_s;
  for (Eigen::Index i = 1; i + 1 < T; ++i)
    p.qdot_rad_per_s.row(i) = (q_rad.row(i + 1) - q_rad.row(i - 1)) / (2.0 * dt_s);
  return p;
}

}  // namespace hst::core
