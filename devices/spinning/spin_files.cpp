#include "devices/spinning/spin_files.h"

#include <opencv2/imgcodecs.hpp>
#include <string_view>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "devices/spinning/cv_image.h"

namespace hst::spin {

void WritePngAtomic(const std::string& path, const Image& image) {
  std::vector<unsigned char> png;
  if (image.empty() || !cv::imencode(".png", ToMat(image), png))
    throw core::InputError(path, 0, 0, "cannot encode the image as PNG");
  core::WriteFileAtomic(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

Image ReadPng(const std::string& path) {
  const cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (m.empty()) throw core::InputError(path, 0, 0, "cannot read this file as an image");
  if (m.depth() != CV_8U || (m.channels() != 1 && m.channels() != 3))
    throw core::InputError(path, 0, 0, "expected an 8-bit grey or colour PNG");
  return FromMat(m);
}

}  // namespace hst::spin
