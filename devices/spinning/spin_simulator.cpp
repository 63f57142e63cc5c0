#include "devices/spinning/spin_simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/spin_random.h"

namespace hst::spin {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// the stream seeds of one trial, so world, sensors and camera noise are independent
struct TrialStreams {
  explicit TrialStreams(std::uint64_t seed) : root(seed) {
    world = root.NextSeed();
    sensors = root.NextSeed();
    vision = root.NextSeed();
  }
  core::SpinRandom root;
  std::uint64_t world = 0, sensors = 0, vision = 0;
};

double WrapToPi(double a) { return a - 2.0 * M_PI * std::round(a / (2.0 * M_PI)); }

}  // namespace

PhysicsOverrides DrawTrialPhysics(const core::SpinParams& params, const TrialSetup& setup) {
  PhysicsOverrides o;
  o.bearing_friction_Nm = params.bearing_friction_Nm;
  if (!setup.vary_world) return o;
  const TrialStreams streams(setup.seed);
  core::SpinRandom rng(streams.world);
  const core::TrialVariability& v = params.trial_variability;
  // clamp so a far tail of the normal cannot make a coefficient non-physical
  o.tip_friction_scale = std::clamp(1.0 + v.tip_friction_sd_rel * rng.Normal(), 0.5, 1.5);
  o.bearing_damping_scale = std::clamp(1.0 + v.bearing_damping_sd_rel * rng.Normal(), 0.2, 3.0);
  return o;
}

TrialResult RunTrial(SpinModel& model, const core::SpinParams& params, core::HandTask& task,
                     const core::HandJoints& q0, const TrialSetup& setup) {
  const TrialStreams streams(setup.seed);
  core::SpinRandom sensor_rng(streams.sensors), vision_rng(streams.vision);
  model.ApplyPhysics(DrawTrialPhysics(params, setup));
  model.Reset(q0);

  const double dt = model.timestep_s();
  const long max_steps = std::lround(setup.max_duration_s / dt);
  const core::HandGeometry& hand = model.hand();
  const core::TrialVariability& noise = params.trial_variability;
  core::VisionChannel camera(params.vision.rate_Hz, params.vision.latency_s, dt);
  const double settle_speed = params.catching.settle_speed_deg_per_s / kRadToDeg;
  const long settle_steps = std::lround(params.catching.settle_time_s / dt);

  TrialResult r;
  core::TrialTrace& tr = r.trace;
  core::TrialOutcome& out = r.outcome;
  const long rows = setup.record_trace ? max_steps : 0;
  tr.t_s.resize(rows);
  tr.q_rad.resize(rows, 4);
  tr.q_ref_rad.resize(rows, 4);
  tr.f_N.resize(rows, 4);
  tr.f_ref_N.resize(rows, 4);
  tr.tau_Nm.resize(rows, 4);
  tr.disk_angle_rad.resize(rows);
  tr.disk_speed_rad_per_s.resize(rows);
  tr.phase.reserve(rows);

  double last_angle = 0.0;     // unwrapping reference for the camera
  bool have_angle = false;
  long still_steps = 0, last_moving_step = -1;
  bool released = false;
  long step = 0;
  for (; step < max_steps; ++step) {
    const double t = step * dt;
    core::HandSensors s = model.ReadSensors();
    s.t_s = t;
    if (setup.sensor_noise) {
      for (int j = 0; j < 4; ++j) s.q_rad(j) += noise.encoder_noise_sd_rad * sensor_rng.Normal();
      for (int f = 0; f < 2; ++f)
        for (int a = 0; a < 2; ++a) s.tip_force_W_N[f](a) += noise.force_noise_sd_N * sensor_rng.Normal();
    }

    // the camera: capture on its own clock, deliver after the latency
    if (setup.vision && camera.CaptureDue(step)) {
      core::VisionFrame frame;
      frame.capture_time_s = t;
      if (const auto raw = setup.vision->MeasureAngle(model, vision_rng)) {
        // aruco angles are known modulo a turn; one frame is far less than half a turn
        frame.angle_rad = have_angle ? last_angle + WrapToPi(*raw - last_angle) : *raw;
        frame.detected = true;
        last_angle = frame.angle_rad;
        have_angle = true;
      }
      camera.Push(frame);
      tr.frames.push_back(frame);
      tr.frames.back().delivery_time_s = frame.capture_time_s + camera.latency_s();
    }
    const auto delivered = camera.PopDelivered(step);

    const core::HandReference ref = task.Step(s, delivered ? &*delivered : nullptr);
    const core::HandJoints tau = core::ControlTorques(hand, params.gains, s, ref);
    model.SetTorques(tau);

    // outcome bookkeeping from what the hand felt and the disk did in this step
    const double disk = model.DiskAngle_rad(), speed = model.DiskSpeed_rad_per_s();
    double fc[4];
    for (int f = 0; f < 2; ++f) {
      const core::ContactFrame cf = core::ContactFrameAt(hand, core::TipPosition(hand, s.q_rad, f));
      const Eigen::Vector2d c = core::WorldToContact(cf, s.tip_force_W_N[f]);
      fc[2 * f] = c(0);
      fc[2 * f + 1] = c(1);
      out.peak_normal_N = std::max(out.peak_normal_N, c(0));
      if (c(0) > 1.0) out.max_friction_ratio = std::max(out.max_friction_ratio, std::abs(c(1) / c(0)));
    }
    out.peak_torque_Nm = std::max(out.peak_torque_Nm, tau.cwiseAbs().maxCoeff());
    out.peak_speed_deg_per_s = std::max(out.peak_speed_deg_per_s, std::abs(speed) * kRadToDeg);
    if (!released && task.phase() == core::HandPhase::kFreeRotation) {
      released = true;
      out.release_speed_deg_per_s = speed * kRadToDeg;
    }
    if (setup.record_trace) {
      tr.t_s(step) = t;
      tr.q_rad.row(step) = s.q_rad.transpose();
      tr.q_ref_rad.row(step) = ref.q_rad.transpose();
      tr.f_N.row(step) << fc[0], fc[1], fc[2], fc[3];
      tr.f_ref_N.row(step) = ref.f_N.transpose();
      tr.tau_Nm.row(step) = tau.transpose();
      tr.disk_angle_rad(step) = disk;
      tr.disk_speed_rad_per_s(step) = speed;
      tr.phase.push_back(task.phase());
    }
    out.final_deg = disk * kRadToDeg;

    if (std::abs(speed) >= settle_speed) {
      still_steps = 0;
      last_moving_step = step;
    } else {
      ++still_steps;
    }
    if (setup.on_step) setup.on_step(step, model);
    if (!model.Step()) out.stable = false;
    const bool settled = still_steps >= settle_steps;
    if (settled && ((setup.stop_when_settled && task.finished()) ||
                    (setup.stop_when_still_after_s >= 0.0 && t >= setup.stop_when_still_after_s))) {
      ++step;
      break;
    }
  }
  if (setup.record_trace && step < rows) {
    tr.t_s.conservativeResize(step);
    tr.q_rad.conservativeResize(step, 4);
    tr.q_ref_rad.conservativeResize(step, 4);
    tr.f_N.conservativeResize(step, 4);
    tr.f_ref_N.conservativeResize(step, 4);
    tr.tau_Nm.conservativeResize(step, 4);
    tr.disk_angle_rad.conservativeResize(step);
    tr.disk_speed_rad_per_s.conservativeResize(step);
  }
  out.finished = task.finished();
  out.target_deg = setup.target_deg;
  out.error_deg = out.final_deg - setup.target_deg;
  out.completion_s = (last_moving_step + 1) * dt - task.manipulation_start_s();
  out.fire_time_s = std::numeric_limits<double>::quiet_NaN();
  return r;
}

}  // namespace hst::spin
