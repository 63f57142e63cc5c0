#include "devices/spinning/marker_texture.h"

#include <opencv2/aruco.hpp>
#include <opencv2/imgcodecs.hpp>

#include "devices/spinning/cv_image.h"
#include "devices/spinning/spin_files.h"

namespace hst::spin {

Image MarkerTextureImage() {
  const cv::Ptr<cv::aruco::Dictionary> dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  cv::Mat code;
  cv::aruco::drawMarker(dict, kMarkerId, 6 * kMarkerCellPx, code, 1);
  cv::Mat texture(8 * kMarkerCellPx, 8 * kMarkerCellPx, CV_8UC1, cv::Scalar(255));
  code.copyTo(texture(cv::Rect(kMarkerCellPx, kMarkerCellPx, code.cols, code.rows)));
  return FromMat(texture);
}

void WriteMarkerTexture(const std::string& png_path) { WritePngAtomic(png_path, MarkerTextureImage()); }

}  // namespace hst::spin
