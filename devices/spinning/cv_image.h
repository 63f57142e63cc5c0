// Internal to hst_spin: views between spin::Image (RGB or grey) and OpenCV matrices (BGR or grey).
#pragma once

#include <opencv2/core.hpp>

#include "devices/spinning/spin_image.h"

namespace hst::spin {

// a BGR (or grey) copy of an Image
cv::Mat ToMat(const Image& image);
// an Image (RGB or grey) from a BGR or grey 8-bit matrix
Image FromMat(const cv::Mat& bgr_or_grey);

}  // namespace hst::spin
