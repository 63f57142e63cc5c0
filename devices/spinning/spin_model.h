// The MJCF hand-and-disk model (assets/spinning/hand_disk.xml) loaded into MuJoCo, with the
// names resolved once, the geometry read back for the controller, and the hand's sensors read
// as the controller sees them.
#pragma once

#include <string>

#include "core/hand_geometry.h"
#include "core/hand_sensors.h"

struct mjModel_;
struct mjData_;

namespace hst::spin {

// clang-format off
// physical parameters a trial may change (the rest is the MJCF's)
struct PhysicsOverrides {
  double tip_friction_scale = 1.0;        // fingertip sliding friction, relative to the MJCF
  double bearing_damping_scale = 1.0;     // disk bearing damping, relative to the MJCF
  double bearing_friction_Nm = 0.0;       // disk bearing Coulomb friction (MJCF frictionloss)
};
// clang-format on

// the bundled model: $HST_ASSETS_DIR/spinning/hand_disk.xml when the variable is set, else the
// source tree's assets folder
std::string DefaultSpinModelPath();

class SpinModel {
 public:
  // load and compile the MJCF; throws core::InputError naming the file and MuJoCo's message,
  // or a missing joint, sensor or actuator
  explicit SpinModel(const std::string& xml_path = DefaultSpinModelPath());
  ~SpinModel();
  SpinModel(const SpinModel&) = delete;
  SpinModel& operator=(const SpinModel&) = delete;

  const std::string& path() const { return path_; }
  const core::HandGeometry& hand() const { return hand_; }
  double timestep_s() const;

  // restore the MJCF's physical parameters, then apply these
  void ApplyPhysics(const PhysicsOverrides& overrides);
  // disk at angle 0 and at rest, fingers at rest at q, time 0; sensors computed
  void Reset(const core::HandJoints& q_rad);

  // the hand's sensors, noise-free; the force sensors (tip site frame, turning with link 2) are
  // rotated into world axes with the link-2 angle from the encoders, as the hand's firmware would
  core::HandSensors ReadSensors() const;
  // the disk's true state: for evaluation and the truth vision back-end only
  double DiskAngle_rad() const;
  double DiskSpeed_rad_per_s() const;

  // put the disk at an angle for rendering only (positions recomputed, nothing else): exposure
  // blur renders the disk along its recent path, then puts it back
  void PoseDiskForRendering(double angle_rad);

  // motor torques (clipped by MuJoCo to the MJCF ctrlrange as well)
  void SetTorques(const core::HandJoints& tau_Nm);
  // one physics step; false when MuJoCo reported an instability (it then resets the state)
  bool Step();
  double time_s() const;

  mjModel_* model() { return m_; }
  mjData_* data() { return d_; }
  const mjModel_* model() const { return m_; }
  const mjData_* data() const { return d_; }
  int camera_id() const { return camera_id_; }

 private:
  std::string path_;
  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;
  core::HandGeometry hand_;
  // resolved addresses
  int finger_qpos_[4], finger_dof_[4], actuator_[4];
  int disk_qpos_ = -1, disk_dof_ = -1;
  int sens_q_[4], sens_qdot_[4], sens_touch_[2], sens_force_[2], sens_disk_angle_ = -1, sens_disk_speed_ = -1;
  int tip_geom_[2];
  int camera_id_ = -1;
  // the MJCF's values, restored by ApplyPhysics
  double tip_friction0_[2] = {0, 0};
  double disk_damping0_ = 0.0;
  int bad_qacc_warnings_ = 0;
};

}  // namespace hst::spin
