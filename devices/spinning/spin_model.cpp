#include "devices/spinning/spin_model.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdlib>

#include "core/error.h"

namespace hst::spin {
namespace {

constexpr const char* kFingerJoints[4] = {"f1_j1", "f1_j2", "f2_j1", "f2_j2"};

}  // namespace

std::string DefaultSpinModelPath() {
  if (const char* dir = std::getenv("HST_ASSETS_DIR"); dir && *dir)
    return std::string(dir) + "/spinning/hand_disk.xml";
  return std::string(HST_ASSETS_DIR) + "/spinning/hand_disk.xml";
}

SpinModel::SpinModel(const std::string& xml_path) : path_(xml_path) {
  char error[1024] = "";
  m_ = mj_loadXML(xml_path.c_str(), nullptr, error, sizeof(error));
  if (!m_) throw core::InputError(xml_path, 0, 0, std::string("MuJoCo could not load the model: ") + error);
  d_ = mj_makeData(m_);

  auto id = [&](int type, const std::string& name, const char* what) {
    const int i = mj_name2id(m_, type, name.c_str());
    if (i < 0) {
      mj_deleteData(d_);
      mj_deleteModel(m_);
      m_ = nullptr;
      d_ = nullptr;
      throw core::InputError(xml_path, 0, 0, std::string("the model has no ") + what + " named '" + name + "'");
    }
    return i;
  };
  auto sensor = [&](const std::string& name) { return m_->sensor_adr[id(mjOBJ_SENSOR, name, "sensor")]; };

  for (int j = 0; j < 4; ++j) {
    const int jid = id(mjOBJ_JOINT, kFingerJoints[j], "joint");
    finger_qpos_[j] = m_->jnt_qposadr[jid];
    finger_dof_[j] = m_->jnt_dofadr[jid];
    actuator_[j] = id(mjOBJ_ACTUATOR, kFingerJoints[j], "actuator");
    sens_q_[j] = sensor(std::string(kFingerJoints[j]) + "_pos");
    sens_qdot_[j] = sensor(std::string(kFingerJoints[j]) + "_vel");
  }
  const int disk_joint = id(mjOBJ_JOINT, "disk", "joint");
  disk_qpos_ = m_->jnt_qposadr[disk_joint];
  disk_dof_ = m_->jnt_dofadr[disk_joint];
  sens_disk_angle_ = sensor("disk_angle");
  sens_disk_speed_ = sensor("disk_speed");
  camera_id_ = id(mjOBJ_CAMERA, "top", "camera");

  // the controller's geometry, read back from the compiled model so the MJCF is the one source
  const int disk_body = id(mjOBJ_BODY, "disk", "body");
  hand_.disk_center_W_m = Eigen::Vector2d(m_->body_pos[3 * disk_body], m_->body_pos[3 * disk_body + 1]);
  hand_.disk_radius_m = m_->geom_size[3 * id(mjOBJ_GEOM, "disk_collision", "geom")];
  hand_.disk_inertia_kg_m2 = m_->body_inertia[3 * disk_body + 2];
  for (int f = 0; f < 2; ++f) {
    const std::string p = f == 0 ? "f1_" : "f2_";
    const int base = id(mjOBJ_BODY, p + "base", "body");
    const int link2 = id(mjOBJ_BODY, p + "link2", "body");
    const int tip = id(mjOBJ_BODY, p + "tip", "body");
    core::PlanarFinger& finger = hand_.fingers[f];
    finger.base_W_m = Eigen::Vector2d(m_->body_pos[3 * base], m_->body_pos[3 * base + 1]);
    finger.l1_m = Eigen::Vector2d(m_->body_pos[3 * link2], m_->body_pos[3 * link2 + 1]).norm();
    finger.l2_m = Eigen::Vector2d(m_->body_pos[3 * tip], m_->body_pos[3 * tip + 1]).norm();
    // elbows point away from the disk
    finger.elbow_sign = finger.base_W_m.x() < hand_.disk_center_W_m.x() ? -1.0 : 1.0;
    tip_geom_[f] = id(mjOBJ_GEOM, p + "tip", "geom");
    sens_touch_[f] = sensor(p + "touch");
    sens_force_[f] = sensor(p + "force");
    tip_friction0_[f] = m_->geom_friction[3 * tip_geom_[f]];
  }
  hand_.tip_radius_m = m_->geom_size[3 * tip_geom_[0]];
  disk_damping0_ = m_->dof_damping[disk_dof_];
  mj_forward(m_, d_);
}

SpinModel::~SpinModel() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

double SpinModel::timestep_s() const { return m_->opt.timestep; }
double SpinModel::time_s() const { return d_->time; }

void SpinModel::ApplyPhysics(const PhysicsOverrides& o) {
  for (int f = 0; f < 2; ++f) m_->geom_friction[3 * tip_geom_[f]] = tip_friction0_[f] * o.tip_friction_scale;
  m_->dof_damping[disk_dof_] = disk_damping0_ * o.bearing_damping_scale;
  m_->dof_frictionloss[disk_dof_] = o.bearing_friction_Nm;
}

void SpinModel::Reset(const core::HandJoints& q_rad) {
  mj_resetData(m_, d_);
  for (int j = 0; j < 4; ++j) d_->qpos[finger_qpos_[j]] = q_rad(j);
  d_->qpos[disk_qpos_] = 0.0;
  bad_qacc_warnings_ = 0;
  mj_forward(m_, d_);
}

core::HandSensors SpinModel::ReadSensors() const {
  core::HandSensors s;
  s.t_s = d_->time;
  const mjtNum* sd = d_->sensordata;
  for (int j = 0; j < 4; ++j) {
    s.q_rad(j) = sd[sens_q_[j]];
    s.qdot_rad_per_s(j) = sd[sens_qdot_[j]];
  }
  for (int f = 0; f < 2; ++f) {
    s.touch_N[f] = sd[sens_touch_[f]];
    // MuJoCo's force sensor gives the force of the parent (link 2) on the tip body in the site
    // frame; quasi-statically that equals the force the tip applies on the disk
    const double beta = core::LinkTwoAngle(core::FingerJoints(s.q_rad, f));
    const double fx = sd[sens_force_[f]], fy = sd[sens_force_[f] + 1];
    const double c = std::cos(beta), sn = std::sin(beta);
    s.tip_force_W_N[f] = Eigen::Vector2d(c * fx - sn * fy, sn * fx + c * fy);
  }
  return s;
}

double SpinModel::DiskAngle_rad() const { return d_->sensordata[sens_disk_angle_]; }
double SpinModel::DiskSpeed_rad_per_s() const { return d_->sensordata[sens_disk_speed_]; }

void SpinModel::PoseDiskForRendering(double angle_rad) {
  d_->qpos[disk_qpos_] = angle_rad;
  mj_kinematics(m_, d_);
}

void SpinModel::SetTorques(const core::HandJoints& tau_Nm) {
  for (int j = 0; j < 4; ++j) d_->ctrl[actuator_[j]] = tau_Nm(j);
}

bool SpinModel::Step() {
  mj_step(m_, d_);
  const int n = d_->warning[mjWARN_BADQACC].number;
  const bool ok = n == bad_qacc_warnings_;
  bad_qacc_warnings_ = n;
  return ok;
}

}  // namespace hst::spin
