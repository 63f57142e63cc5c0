#include "ui/gallery_data.h"

#include <cmath>
#include <numbers>

namespace hst::ui {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDuration_s = 6.0;
constexpr int kSamples = 240;

// the skill: a figure eight in the xy-plane with a slow rise and fall in z, metres
Eigen::Vector3d Path(double t_s) {
  const double u = 2 * kPi * t_s / kDuration_s;
  return {0.020 * std::sin(2 * u), 0.035 * std::sin(u), 0.012 * std::cos(u) - 0.004};
}

// the spread across demonstrations grows where the path turns, metres
Eigen::Vector3d Sigma(double t_s) {
  const double u = 2 * kPi * t_s / kDuration_s;
  const double s = 0.0012 + 0.0018 * std::pow(std::sin(u), 2);
  return {s, 0.7 * s + 0.0006, 0.5 * s + 0.0004};
}

}  // namespace

GalleryData MakeGalleryData() {
  GalleryData d;
  d.t_s.resize(kSamples);
  d.gmr_mean_m.resize(3, kSamples);
  d.attempt_m.resize(3, kSamples);
  for (int i = 0; i < kSamples; ++i) {
    const double t = kDuration_s * i / (kSamples - 1);
    d.t_s[i] = t;
    d.gmr_mean_m.col(i) = Path(t);
    const Eigen::Vector3d s = Sigma(t);
    Eigen::Matrix3d c = s.array().square().matrix().asDiagonal();
    // a little x-y correlation, as real demonstrations have
    c(0, 1) = c(1, 0) = 0.3 * s(0) * s(1);
    d.gmr_cov_m2.push_back(c);
    // the trainee lags a little and overshoots the turns
    const double u = 2 * kPi * t / kDuration_s;
    d.attempt_m.col(i) = Path(std::max(0.0, t - 0.12)) + Eigen::Vector3d(0.003 * std::sin(3 * u), 0.002 * std::cos(2 * u), 0.0015);
  }
  // five demonstrations: the path with smooth, different deviations of about one sigma
  for (int m = 0; m < 5; ++m) {
    Eigen::Matrix3Xd demo(3, kSamples);
    for (int i = 0; i < kSamples; ++i) {
      const double t = d.t_s[i], u = 2 * kPi * t / kDuration_s;
      const Eigen::Vector3d s = Sigma(t);
      const double phase = 1.3 * m;
      demo.col(i) = Path(t) + Eigen::Vector3d(s(0) * 1.4 * std::sin(u + phase), s(1) * 1.2 * std::cos(2 * u + phase),
                                              s(2) * 1.5 * std::sin(3 * u - phase));
    }
    d.demos_m.push_back(demo);
  }
  // a GMM of five components spread along the path, elongated along it
  const int K = 5;
  d.gmm.weights = Eigen::VectorXd::Constant(K, 1.0 / K);
  d.gmm.means.resize(K, 3);
  for (int k = 0; k < K; ++k) {
    const double t = kDuration_s * (k + 0.5) / K;
    const Eigen::Vector3d p = Path(t), v = (Path(t + 0.01) - Path(t - 0.01)).normalized();
    d.gmm.means.row(k) = p.transpose();
    const Eigen::Vector3d s = Sigma(t);
    // along the path 4 mm, across it the demonstrations' spread
    Eigen::Matrix3d c = Eigen::Matrix3d::Identity() * std::pow(s.mean() * 1.2, 2) + v * v.transpose() * std::pow(0.006, 2);
    d.gmm.covariances.push_back(c);
  }
  d.bic_k = {1, 2, 3, 4, 5, 6, 7, 8};
  d.bic = {-1520, -1835, -2010, -2094, -2081, -2052, -2019, -1987};
  d.bic_incremental = {-1520, -1790, -1968, -2077, -2070, -2041, -2013, -1975};
  for (int i = 0; i < 12; ++i) d.trial.push_back(i + 1);
  d.trial_loglik = {-17.8, -15.6, -14.1, -13.0, -12.2, -11.1, -11.6, -10.3, -9.8, -9.1, -9.4, -8.6};
  return d;
}

}  // namespace hst::ui
