#include "devices/force_effects.h"

#include <algorithm>

namespace hst::dev {

WorkspaceWalls::WorkspaceWalls(const DeviceSpec& spec, const WorkspaceWallOptions& options)
    : options_(options) {
  options_.stiffness_N_per_m = std::min(options_.stiffness_N_per_m, spec.max_stiffness_N_per_m);
  options_.damping_Ns_per_m = std::min(options_.damping_Ns_per_m, spec.max_damping_Ns_per_m);
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(options_.margin_m);
  min_D_m_ = spec.workspace_min_D_m + margin;
  max_D_m_ = spec.workspace_max_D_m - margin;
}

Eigen::Vector3d WorkspaceWalls::Force(double /*t_s*/, const DeviceState& state) {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const double p = state.p_D_m[i], v = state.v_D_m_per_s[i];
    // penetration beyond the wall, and damping only while moving further out
    if (p > max_D_m_[i]) {
      f[i] = -options_.stiffness_N_per_m * (p - max_D_m_[i]) - options_.damping_Ns_per_m * std::max(v, 0.0);
    } else if (p < min_D_m_[i]) {
      f[i] = options_.stiffness_N_per_m * (min_D_m_[i] - p) - options_.damping_Ns_per_m * std::min(v, 0.0);
    }
  }
  return f;
}

}  // namespace hst::dev
