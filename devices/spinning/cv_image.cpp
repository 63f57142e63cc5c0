#include "devices/spinning/cv_image.h"

#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace hst::spin {

cv::Mat ToMat(const Image& image) {
  HST_ASSERT((image.channels == 1 || image.channels == 3) && "images are grey or RGB");
  const cv::Mat view(image.height, image.width, image.channels == 3 ? CV_8UC3 : CV_8UC1,
                     const_cast<std::uint8_t*>(image.pixels.data()));
  cv::Mat out;
  if (image.channels == 3) cv::cvtColor(view, out, cv::COLOR_RGB2BGR);
  else out = view.clone();
  return out;
}

Image FromMat(const cv::Mat& m) {
  HST_ASSERT(m.depth() == CV_8U && (m.channels() == 1 || m.channels() == 3) && "8-bit grey or BGR");
  cv::Mat rgb;
  if (m.channels() == 3) cv::cvtColor(m, rgb, cv::COLOR_BGR2RGB);
  else rgb = m.isContinuous() ? m : m.clone();
  if (!rgb.isContinuous()) rgb = rgb.clone();
  Image image;
  image.width = rgb.cols;
  image.height = rgb.rows;
  image.channels = rgb.channels();
  image.pixels.assign(rgb.data, rgb.data + rgb.total() * rgb.elemSize());
  return image;
}

}  // namespace hst::spin
