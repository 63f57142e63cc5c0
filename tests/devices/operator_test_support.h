// Shared helpers of the simulated-operator tests: a smooth 3-D test gesture and runs of guided
// and unguided trials through the real servo loop in virtual time.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/reference_trajectory.h"
#include "devices/servo_loop.h"

namespace hst::dev::testing {

// a two-stroke 3-D gesture of about 3 s, 10 cm of path: a curve left and forward, then up
inline core::ReferenceTrajectory TestGesture(double duration_s = 3.0, const Eigen::Vector3d& offset = {0, 0, 0}) {
  const int n = 300;
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n, 0.0, duration_s);
  Eigen::MatrixXd p(n, 3);
  for (int i = 0; i < n; ++i) {
    const double s = t[i] / duration_s;
    const double mj = s * s * s * (10 - 15 * s + 6 * s * s);
    p.row(i) << 0.025 * std::sin(std::numbers::pi * mj), -0.03 + 0.06 * mj, 0.02 * std::sin(2 * std::numbers::pi * mj);
    p.row(i) += offset.transpose();
  }
  return core::ReferenceTrajectory::FromSamples(t, p);
}

// the samples of a run while a button was held (an unguided attempt) or while guidance followed
struct Trace {
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> p_D_m;
  std::vector<Eigen::Vector3d> f_D_N;
  double duration_s() const { return t_s.empty() ? 0.0 : t_s.back() - t_s.front(); }
};

// RMS distance between a trace and the reference after normalising both to [0, 1] in time
inline double NormalisedRms(const Trace& trace, const core::ReferenceTrajectory& ref) {
  if (trace.t_s.size() < 2) return 1.0;
  const int n = 200;
  double sum = 0.0;
  const double t0 = trace.t_s.front(), span = trace.duration_s();
  std::size_t k = 0;
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / (n - 1);
    const double t = t0 + s * span;
    while (k + 2 < trace.t_s.size() && trace.t_s[k + 1] < t) ++k;
    const double f = std::clamp((t - trace.t_s[k]) / (trace.t_s[k + 1] - trace.t_s[k]), 0.0, 1.0);
    const Eigen::Vector3d p = (1 - f) * trace.p_D_m[k] + f * trace.p_D_m[k + 1];
    sum += (p - ref.At(ref.start_s() + s * ref.duration_s()).p_m).squaredNorm();
  }
  return std::sqrt(sum / n);
}

// run guidance along the loop's trajectory to the end; the trace of the follow phase
inline Trace GuidedTrial(ServoLoop& loop, const core::GuidanceOptions& options = {}) {
  loop.Send(ServoCommand::StartGuidance(options));
  Trace trace;
  ServoSnapshot s;
  for (int k = 0; k < 60000; ++k) {
    loop.Step(0.001);
    loop.Latest(&s);
    if (s.guidance.phase == core::GuidancePhase::kFollow) {
      trace.t_s.push_back(s.t_s);
      trace.p_D_m.push_back(s.device.p_D_m);
      trace.f_D_N.push_back(s.f_cmd_D_N);
    }
    if (k > 10 && (s.guidance.phase == core::GuidancePhase::kDone || s.guidance.phase == core::GuidancePhase::kIdle)) break;
  }
  return trace;
}

// ask the simulated operator to perform (demonstration `index`, or a novice's unguided attempt);
// the trace of the samples while it held the record button
inline Trace PerformedTrial(ServoLoop& loop, int index = 0, std::uint32_t button = 0x4) {
  OperatorCommand perform;
  perform.type = OperatorCommandType::kPerform;
  perform.index = index;
  loop.Send(ServoCommand::Operator(perform));
  Trace trace;
  ServoSnapshot s;
  bool began = false;
  for (int k = 0; k < 60000; ++k) {
    loop.Step(0.001);
    loop.Latest(&s);
    const bool down = (s.device.buttons & button) != 0;
    if (down) {
      began = true;
      trace.t_s.push_back(s.t_s);
      trace.p_D_m.push_back(s.device.p_D_m);
      trace.f_D_N.push_back(s.f_cmd_D_N);
    } else if (began) {
      break;
    }
  }
  loop.StepFor(0.3);  // let the hand settle before whatever comes next
  return trace;
}

}  // namespace hst::dev::testing
