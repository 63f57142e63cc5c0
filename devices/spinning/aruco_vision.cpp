#include "devices/spinning/aruco_vision.h"

#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "devices/spinning/cv_image.h"
#include "devices/spinning/marker_texture.h"
#include "devices/spinning/spin_model.h"

namespace hst::spin {

std::optional<MarkerDetection> DetectMarker(const Image& image) {
  static const cv::Ptr<cv::aruco::Dictionary> dict =
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
  // sub-pixel corners: ~0.1 deg rms on the rendered 640x480 view instead of ~0.3 deg
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  const cv::Mat m = ToMat(image);
  cv::Mat grey;
  if (m.channels() == 3) cv::cvtColor(m, grey, cv::COLOR_BGR2GRAY);
  else grey = m;
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(grey, dict, corners, ids, params);
  for (size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] != kMarkerId || corners[i].size() != 4) continue;
    MarkerDetection det;
    // each edge k (corner k -> k+1) points along the tag's x axis turned by k * 90 deg (image y
    // is down, so angles grow clockwise); the circular mean of the four is the tag's angle
    double sx = 0.0, sy = 0.0, cx = 0.0, cy = 0.0;
    for (int k = 0; k < 4; ++k) {
      const cv::Point2f e = corners[i][(k + 1) % 4] - corners[i][k];
      const double a = std::atan2(e.y, e.x) - k * M_PI / 2.0;
      sx += std::cos(a);
      sy += std::sin(a);
      cx += corners[i][k].x;
      cy += corners[i][k].y;
      det.corners_px[k] = {corners[i][k].x, corners[i][k].y};
    }
    det.angle_rad = std::atan2(sy, sx);
    det.center_x_px = cx / 4.0;
    det.center_y_px = cy / 4.0;
    return det;
  }
  return std::nullopt;
}

ArucoVision::ArucoVision(const SpinModel& model, const ArucoOptions& options)
    : renderer_(model), options_(options) {}

std::optional<double> ArucoVision::MeasureAngle(SpinModel& model, core::SpinRandom& noise) {
  cv::Mat frame;
  if (options_.exposure_s > 0.0 && options_.exposure_samples > 1) {
    // the disk swept its recent path while the shutter was open
    const double angle = model.DiskAngle_rad(), speed = model.DiskSpeed_rad_per_s();
    cv::Mat sum;
    for (int k = 0; k < options_.exposure_samples; ++k) {
      const double back = options_.exposure_s * k / (options_.exposure_samples - 1);
      model.PoseDiskForRendering(angle - speed * back);
      cv::Mat f;
      ToMat(renderer_.Render(model)).convertTo(f, CV_32FC3);
      if (sum.empty()) sum = f;
      else sum += f;
    }
    model.PoseDiskForRendering(angle);
    sum.convertTo(frame, CV_8UC3, 1.0 / options_.exposure_samples);
  } else {
    frame = ToMat(renderer_.Render(model));
  }
  if (options_.pixel_noise_sd > 0.0) {
    cv::Mat f;
    frame.convertTo(f, CV_32FC3);
    for (int y = 0; y < f.rows; ++y)
      for (int x = 0; x < f.cols; ++x)
        for (int ch = 0; ch < 3; ++ch) f.at<cv::Vec3f>(y, x)[ch] += static_cast<float>(options_.pixel_noise_sd * noise.Normal());
    f.convertTo(frame, CV_8UC3);  // saturating
  }
  last_image_ = FromMat(frame);
  last_detection_ = DetectMarker(last_image_);
  if (!last_detection_) return std::nullopt;
  return last_detection_->angle_rad;
}

}  // namespace hst::spin
