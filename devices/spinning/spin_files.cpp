#include "devices/spinning/spin_files.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "core/error.h"
#include "devices/spinning/cv_image.h"

namespace hst::spin {

void WriteTextAtomic(const std::string& path, std::string_view contents) {
  const std::string temp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw core::InputError(path, 0, 0, std::string("cannot create: ") + std::strerror(errno));
  size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = errno;
      ::close(fd);
      ::unlink(temp.c_str());
      throw core::InputError(path, 0, 0, std::string("cannot write: ") + std::strerror(e));
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0 || ::rename(temp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(temp.c_str());
    throw core::InputError(path, 0, 0, std::string("cannot write: ") + std::strerror(e));
  }
}

void WritePngAtomic(const std::string& path, const Image& image) {
  std::vector<unsigned char> png;
  if (image.empty() || !cv::imencode(".png", ToMat(image), png)) throw core::InputError(path, 0, 0, "cannot encode the image as PNG");
  WriteTextAtomic(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace hst::spin

namespace hst::spin {

Image ReadPng(const std::string& path) {
  const cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (m.empty()) throw core::InputError(path, 0, 0, "cannot read this file as an image");
  if (m.depth() != CV_8U || (m.channels() != 1 && m.channels() != 3))
    throw core::InputError(path, 0, 0, "expected an 8-bit grey or colour PNG");
  return FromMat(m);
}

}  // namespace hst::spin
