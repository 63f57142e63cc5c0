// The two frames of the real Falcon and the one transform between them.
//
// Frame N, libnifalcon's device frame (its kinematics' own axes and units, what `--frame
// nifalcon` prints): metres, origin on the device axis at the plane of the motor (leg base)
// frame, x to the user's right, y up, z out of the device front toward the user. The grip
// lives at z of about 0.08..0.17 m.
//
// Frame D, the project's device frame (devices/haptic_device.h, CHAI3D convention): metres,
// x toward the user, y to the user's right, z up, origin at the workspace centre.
//
//     p_D = R (p_N - c_N)        f_D = R f_N        R: (x_N, y_N, z_N) -> (z_N, x_N, y_N)
//     p_N = R^T p_D + c_N        f_N = R^T f_D      (a rotation: det R = +1)
//
// The centre c_N = (0, 0, 0.120) m is our choice, not libnifalcon's: its getWorkspaceOrigin()
// and HAPI say 0.150, the old CHAI3D/Dimple port 0.100. libnifalcon's own cube demo spans z
// 0.095..0.155 and asks the user to pull the grip out past z = 0.170. With libnifalcon's geometry
// the +-40 mm cube around z = 0.120 lies wholly within the legs' reach with condition numbers of
// J at most 10; around 0.150 only 80 % of it does (tests/devices/falcon_kinematics_test.cpp).
// Axis directions come from the Dimple port's remapping: confirm them with `falcon bringup`,
// whose per-axis force check says which way the grip should move.
#pragma once

#include <Eigen/Core>

namespace hst::dev {

inline const Eigen::Vector3d kFalconWorkspaceCentre_N_m{0.0, 0.0, 0.120};
// the workspace box of frame D: every point of it is reachable (tests/devices check this)
inline constexpr double kFalconWorkspaceHalfWidth_m = 0.040;

inline Eigen::Vector3d FalconPositionNToD(const Eigen::Vector3d& p_N_m) {
  const Eigen::Vector3d q = p_N_m - kFalconWorkspaceCentre_N_m;
  return {q.z(), q.x(), q.y()};
}

inline Eigen::Vector3d FalconPositionDToN(const Eigen::Vector3d& p_D_m) {
  return Eigen::Vector3d{p_D_m.y(), p_D_m.z(), p_D_m.x()} + kFalconWorkspaceCentre_N_m;
}

// forces and velocities: the rotation only
inline Eigen::Vector3d FalconVectorNToD(const Eigen::Vector3d& v_N) { return {v_N.z(), v_N.x(), v_N.y()}; }
inline Eigen::Vector3d FalconVectorDToN(const Eigen::Vector3d& v_D) { return {v_D.y(), v_D.z(), v_D.x()}; }

}  // namespace hst::dev
