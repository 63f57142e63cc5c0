// Smooth random 3-D error fields for the simulated operators: a few low-frequency sinusoids per
// axis with random phases, as a function of the movement's phase s in [0, 1]. This is how a
// remembered path or an unguided attempt deviates from the ideal one: slowly, not sample by sample.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <numbers>
#include <random>

namespace hst::dev {

class SmoothNoise3 {
 public:
  static constexpr int kHarmonics = 4;  // 0.5, 1, 1.5 and 2 cycles over the movement

  SmoothNoise3() = default;

  // a new field whose 3-D error has RMS about rms_m over s in [0, 1]
  template <typename Rng>
  void Draw(double rms_m, Rng& rng) {
    std::uniform_real_distribution<double> phase(0.0, 2 * std::numbers::pi);
    std::uniform_real_distribution<double> spread(0.5, 1.5);
    // amplitudes fall as 1/j; per axis RMS = rms / sqrt(3), and sum a_j^2 / 2 = that squared
    double norm2 = 0.0;
    for (int j = 1; j <= kHarmonics; ++j) norm2 += 1.0 / (j * j) / 2.0;
    const double per_axis = rms_m / std::sqrt(3.0) / std::sqrt(norm2);
    for (int a = 0; a < 3; ++a) {
      for (int j = 0; j < kHarmonics; ++j) {
        amplitude_[a][j] = per_axis * spread(rng) / (j + 1);
        phase_[a][j] = phase(rng);
      }
    }
  }

  Eigen::Vector3d At(double s) const {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    for (int a = 0; a < 3; ++a) {
      for (int j = 0; j < kHarmonics; ++j) {
        e[a] += amplitude_[a][j] * std::sin(std::numbers::pi * (j + 1) * s + phase_[a][j]);
      }
    }
    return e;
  }

 private:
  std::array<std::array<double, kHarmonics>, 3> amplitude_{};
  std::array<std::array<double, kHarmonics>, 3> phase_{};
};

}  // namespace hst::dev
