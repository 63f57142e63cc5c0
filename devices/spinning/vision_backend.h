// What measures the disk angle in a camera frame. Two back-ends:
//   - TruthVision: the simulator's disk angle plus Gaussian noise (fast batches, tests)
//   - ArucoVision (aruco_vision.h): MuJoCo's renderer off-screen through the top camera, then
//     OpenCV's aruco detector on the image (the real thing; needs a current GL context)
// Timing (12.5 Hz, 80 ms latency) is core::VisionChannel's job; unwrapping is the simulator's.
#pragma once

#include <optional>

#include "core/spin_random.h"

namespace hst::spin {

class SpinModel;

class VisionBackend {
 public:
  virtual ~VisionBackend() = default;
  // the disk angle (clockwise, any multiple of 2 pi) seen in a frame taken now; nullopt when
  // the marker is not found
  virtual std::optional<double> MeasureAngle(SpinModel& model, core::SpinRandom& noise) = 0;
  virtual const char* name() const = 0;
};

class TruthVision : public VisionBackend {
 public:
  explicit TruthVision(double noise_sd_rad) : noise_sd_rad_(noise_sd_rad) {}
  std::optional<double> MeasureAngle(SpinModel& model, core::SpinRandom& noise) override;
  const char* name() const override { return "truth"; }

 private:
  double noise_sd_rad_;
};

}  // namespace hst::spin
