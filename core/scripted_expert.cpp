#include "core/scripted_expert.h"

#include <cmath>

#include "core/error.h"
#include "core/quintic_segment.h"

namespace hst::core {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
// tip polar angles at the horizontal grasp: finger 1 on the left, finger 2 on the right
constexpr double kHomeTheta[2] = {M_PI, 0.0};

HandJoints SolvePose(const HandGeometry& hand, double rho_m, const std::array<double, 2>& theta) {
  HandJoints q;
  const bool ok = HandInverseKinematics(hand, {rho_m, rho_m}, theta, &q);
  HST_ASSERT(ok && "the planned fingertip pose must be reachable (check the MJCF geometry)");
  return q;
}

}  // namespace

ExpertStyle NominalExpertStyle(const SpinParams& params) {
  ExpertStyle s;
  s.windup_deg = params.expert.windup_deg;
  s.spin_speed_deg_per_s = params.expert.spin_speed_deg_per_s;
  s.squeeze_N = params.expert.squeeze_N;
  return s;
}

ExpertStyle DrawExpertStyle(const SpinParams& params, SpinRandom& rng) {
  const ExpertVariability& v = params.demo_variability;
  ExpertStyle s = NominalExpertStyle(params);
  s.windup_deg = rng.Normal(s.windup_deg, v.windup_sd_deg);
  s.spin_speed_deg_per_s *= 1.0 + v.speed_sd_rel * rng.Normal();
  s.spin_shift_s = v.spin_shift_sd_s * rng.Normal();
  s.windup_duration_scale = 1.0 + v.windup_duration_sd_rel * rng.Normal();
  s.spin_duration_scale = 1.0 + v.spin_duration_sd_rel * rng.Normal();
  s.squeeze_N = rng.Normal(s.squeeze_N, v.squeeze_sd_N);
  return s;
}

SpinTimeline ExpertTimeline(const SpinParams& params, const ExpertStyle& style) {
  const SpinTimeline& n = params.timeline;
  SpinTimeline t = n;
  t.windup_end_s = n.windup_start_s + (n.windup_end_s - n.windup_start_s) * style.windup_duration_scale;
  const double pause = n.spin_start_s - n.windup_end_s;
  t.spin_start_s = t.windup_end_s + pause + style.spin_shift_s;
  t.release_start_s = t.spin_start_s + (n.release_start_s - n.spin_start_s) * style.spin_duration_scale;
  t.return_start_s = t.release_start_s + (n.return_start_s - n.release_start_s);
  t.return_end_s = t.return_start_s + (n.return_end_s - n.return_start_s);
  HST_ASSERT(t.return_end_s < t.end_s && "the perturbed motion must end inside the window");
  return t;
}

HandJoints OpenPose(const HandGeometry& hand, const SpinParams& params) {
  return SolvePose(hand, hand.contact_radius_m() + params.expert.open_clearance_m,
                   {kHomeTheta[0], kHomeTheta[1]});
}

HandJoints CatchReadyPose(const HandGeometry& hand, const SpinParams& params) {
  const double off = params.expert.catch_offset_deg * kDegToRad;
  return SolvePose(hand, hand.contact_radius_m() + params.expert.open_clearance_m,
                   {kHomeTheta[0] + off, kHomeTheta[1] + off});
}

ReferenceProfile PlanExpertMotion(const HandGeometry& hand, const SpinParams& params,
                                  const ExpertStyle& style) {
  const SpinTimeline tl = ExpertTimeline(params, style);
  const double dt = 0.001;
  const int T = static_cast<int>(std::lround(tl.end_s / dt));
  const double rho_open = hand.contact_radius_m() + params.expert.open_clearance_m;
  const double rho_grasp = hand.contact_radius_m() - params.expert.grasp_depth_m;
  const double psi_w = style.windup_deg * kDegToRad;
  const double omega = style.spin_speed_deg_per_s * kDegToRad;
  const double d_wind = tl.windup_end_s - tl.windup_start_s;
  const double d_spin = tl.release_start_s - tl.spin_start_s;
  const double d_release = tl.return_start_s - tl.release_start_s;
  const RollingContact roll[2] = {RollingContact(hand, 0, kHomeTheta[0], 0.0),
                                  RollingContact(hand, 1, kHomeTheta[1], 0.0)};

  // the disk plan: angle and acceleration (clockwise) up to the release
  auto disk_angle = [&](double t) {
    if (t < tl.windup_start_s) return 0.0;
    if (t < tl.spin_start_s) return psi_w * MinJerk((t - tl.windup_start_s) / d_wind);
    if (t < tl.release_start_s) return psi_w + omega * d_spin * MinJerkIntegral((t - tl.spin_start_s) / d_spin);
    return psi_w + 0.5 * omega * d_spin + omega * (t - tl.release_start_s);
  };
  auto disk_accel = [&](double t) {
    if (t >= tl.windup_start_s && t < tl.windup_end_s)
      return psi_w * MinJerkAccel((t - tl.windup_start_s) / d_wind) / (d_wind * d_wind);
    if (t >= tl.spin_start_s && t < tl.release_start_s)
      return omega * MinJerkRate((t - tl.spin_start_s) / d_spin) / d_spin;
    return 0.0;
  };
  // the rolling tip angles, and their rates at the release (kept while opening)
  const double psi_rel = disk_angle(tl.release_start_s);
  double theta_rel[2], theta_rate_rel[2];
  for (int f = 0; f < 2; ++f) {
    theta_rel[f] = roll[f].TipAngleFor(psi_rel);
    const double h = 1e-5;
    theta_rate_rel[f] = (roll[f].TipAngleFor(psi_rel + h) - roll[f].TipAngleFor(psi_rel - h)) / (2 * h) * omega;
  }
  // the fingertip plan up to the return: radius and rolling angle
  auto pose_before_return = [&](double t) {
    double rho = rho_open;
    if (t >= tl.grasp_start_s && t < tl.squeeze_start_s)
      rho = rho_open + (rho_grasp - rho_open) * MinJerk((t - tl.grasp_start_s) / (tl.squeeze_start_s - tl.grasp_start_s));
    else if (t >= tl.squeeze_start_s && t < tl.release_start_s)
      rho = rho_grasp;
    std::array<double, 2> theta{kHomeTheta[0], kHomeTheta[1]};
    if (t >= tl.windup_start_s && t < tl.release_start_s) {
      for (int f = 0; f < 2; ++f) theta[f] = roll[f].TipAngleFor(disk_angle(t));
    } else if (t >= tl.release_start_s) {
      const double u = (t - tl.release_start_s) / d_release;
      rho = rho_grasp + (rho_open - rho_grasp) * MinJerk(u);
      for (int f = 0; f < 2; ++f) theta[f] = theta_rel[f] + theta_rate_rel[f] * (t - tl.release_start_s);
    }
    return SolvePose(hand, rho, theta);
  };

  // the return: joint-space quintic from the moving state to the catch-ready pose at rest
  const HandJoints q_rs = pose_before_return(tl.return_start_s);
  const HandJoints qdot_rs = (q_rs - pose_before_return(tl.return_start_s - 1e-4)) / 1e-4;
  const HandJoints q_ready = CatchReadyPose(hand, params);
  QuinticSegment back[4];
  for (int j = 0; j < 4; ++j)
    back[j] = QuinticSegment(q_rs(j), qdot_rs(j), 0, q_ready(j), 0, 0, tl.return_end_s - tl.return_start_s);

  Eigen::MatrixXd q(T, 4), f(T, 4);
  for (int k = 0; k < T; ++k) {
    const double t = k * dt;
    HandJoints qk;
    if (t < tl.return_start_s) {
      qk = pose_before_return(t);
    } else {
      for (int j = 0; j < 4; ++j) qk(j) = back[j].Position(t - tl.return_start_s);
    }
    // keep every joint continuous with the previous sample
    if (k > 0)
      for (int j = 0; j < 4; ++j) qk(j) += 2.0 * M_PI * std::round((q(k - 1, j) - qk(j)) / (2.0 * M_PI));
    q.row(k) = qk.transpose();

    double fn = 0.0;
    if (t >= tl.squeeze_start_s && t < tl.release_start_s)
      fn = style.squeeze_N * MinJerk((t - tl.squeeze_start_s) / (tl.squeeze_end_s - tl.squeeze_start_s));
    const double ft = hand.disk_inertia_kg_m2 * disk_accel(t) / (2.0 * hand.disk_radius_m);
    f.row(k) << fn, ft, fn, ft;
  }
  return MakeReferenceProfile(0.0, dt, q, f, tl);
}

}  // namespace hst::core
