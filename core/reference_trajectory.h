// The path a guidance controller follows: positions over time (a GMR mean, or any sampled
// trajectory) with, optionally, the covariance around it (the GMR "tube").
//
// Between samples the position is a cubic Hermite spline with finite-difference tangents
// (Catmull-Rom on non-uniform times), so position and velocity are continuous even when the
// reference has only the paper's 40 samples. Sampling is allocation-free and O(log N), which is
// what the 1 kHz servo loop needs. Before the first and after the last sample it holds the end
// point with zero velocity.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace hst::core {

// clang-format off
struct ReferencePoint {
  Eigen::Vector3d p_m = Eigen::Vector3d::Zero();        // position, device frame, m
  Eigen::Vector3d v_m_per_s = Eigen::Vector3d::Zero();  // velocity, m/s
  Eigen::Matrix3d covariance_m2 = Eigen::Matrix3d::Zero();  // tube covariance, m^2 (zero without a tube)
};
// clang-format on

class ReferenceTrajectory {
 public:
  ReferenceTrajectory() = default;

  // samples at strictly increasing times t_s (N >= 2), positions p_m (N x 3), and optionally one
  // symmetric positive semi-definite covariance per sample (N of 3 x 3, or empty);
  // throws InputError when shapes disagree, times do not increase, or a value is not finite
  static ReferenceTrajectory FromSamples(const Eigen::VectorXd& t_s, const Eigen::MatrixXd& p_m,
                                         const std::vector<Eigen::Matrix3d>& covariances_m2 = {});

  bool empty() const { return t_s_.size() == 0; }
  int samples() const { return static_cast<int>(t_s_.size()); }
  bool has_tube() const { return !covariances_m2_.empty(); }
  double start_s() const { return t_s_[0]; }
  double end_s() const { return t_s_[t_s_.size() - 1]; }
  double duration_s() const { return end_s() - start_s(); }
  const Eigen::VectorXd& times_s() const { return t_s_; }
  const Eigen::MatrixXd& positions_m() const { return p_m_; }  // (N x 3)
  Eigen::Vector3d StartPoint() const { return p_m_.row(0).transpose(); }
  Eigen::Vector3d EndPoint() const { return p_m_.row(p_m_.rows() - 1).transpose(); }

  // the reference at time t_s (clamped to the end points outside [start, end]); no allocation
  ReferencePoint At(double t_s) const;

 private:
  // clang-format off
  Eigen::VectorXd t_s_;                         // sample times, s                  (N)
  Eigen::MatrixXd p_m_;                         // sample positions, m              (N x 3)
  Eigen::MatrixXd tangents_m_per_s_;            // Hermite tangents, m/s            (N x 3)
  std::vector<Eigen::Matrix3d> covariances_m2_; // tube covariance per sample, m^2  (N or empty)
  // clang-format on
};

}  // namespace hst::core
