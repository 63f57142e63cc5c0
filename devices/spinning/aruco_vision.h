// The real vision back-end: render the top camera's frame with MuJoCo, find the ArUco tag with
// OpenCV's detector (DICT_4X4_50, sub-pixel corners) and read the disk angle from its edges.
// Rendered frames are sharper than a real camera's; exposure blur and pixel noise are options.
#pragma once

#include <array>
#include <optional>

#include "devices/spinning/scene_renderer.h"
#include "devices/spinning/spin_image.h"
#include "devices/spinning/vision_backend.h"

namespace hst::spin {

// clang-format off
struct ArucoOptions {
  double exposure_s = 0.0;       // motion blur: average renders over this exposure (0: none)
  int exposure_samples = 4;      //   ... this many
  double pixel_noise_sd = 0.0;   // Gaussian image noise, grey levels (0..255)
};

struct MarkerDetection {
  double angle_rad = 0.0;        // the tag's rotation in the image, clockwise (= disk angle)
  double center_x_px = 0.0;      // tag centre in the image
  double center_y_px = 0.0;
  std::array<std::array<float, 2>, 4> corners_px{};  // the 4 corners (x, y), detector order
};
// clang-format on

// the tag (id 0) in an RGB or grey image; nullopt when it is not found
std::optional<MarkerDetection> DetectMarker(const Image& image);

class ArucoVision : public VisionBackend {
 public:
  // needs a current GL context (see scene_renderer.h)
  explicit ArucoVision(const SpinModel& model, const ArucoOptions& options = {});
  std::optional<double> MeasureAngle(SpinModel& model, core::SpinRandom& noise) override;
  const char* name() const override { return "rendered"; }

  const Image& last_image() const { return last_image_; }  // the last frame, as measured
  const std::optional<MarkerDetection>& last_detection() const { return last_detection_; }

 private:
  SceneRenderer renderer_;
  ArucoOptions options_;
  Image last_image_;
  std::optional<MarkerDetection> last_detection_;
};

}  // namespace hst::spin
