#include "ui/image_io.h"

#include <stb/stb_image_write.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <vector>

namespace hst::ui {

bool WritePng(const std::string& path, const Image& image, std::string* error) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<size_t>(image.width) * image.height * 4) {
    *error = "no image to write to " + path;
    return false;
  }
  // screenshots are opaque: RGB, whatever alpha the framebuffer holds (ImGui's blending leaves
  // partial alpha behind, which image viewers would show as holes)
  std::vector<std::uint8_t> rgb(static_cast<size_t>(image.width) * image.height * 3);
  for (size_t i = 0, j = 0; i < rgb.size(); i += 3, j += 4) {
    rgb[i] = image.rgba[j];
    rgb[i + 1] = image.rgba[j + 1];
    rgb[i + 2] = image.rgba[j + 2];
  }
  // a reader never sees a half-written PNG: write beside it, then rename over it
  const std::string tmp = path + ".tmp";
  if (!stbi_write_png(tmp.c_str(), image.width, image.height, 3, rgb.data(), image.width * 3)) {
    *error = "cannot write " + path + ": " + std::strerror(errno);
    std::remove(tmp.c_str());
    return false;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    *error = "cannot write " + path + ": " + ec.message();
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

}  // namespace hst::ui
