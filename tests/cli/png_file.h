// Reading back the PNGs the CLI writes (stb_image from libstb), and what a person would call a
// picture rather than a blank: how often a colour occurs.
#pragma once

#include <stb/stb_image.h>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

namespace hst::cli_test {

// clang-format off
struct PngFile {
  bool ok = false;                           // decoded
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;             // rows top-down, 3 bytes per pixel
};
// clang-format on

inline PngFile ReadPngFile(const std::string& path) {
  PngFile png;
  int channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &png.width, &png.height, &channels, 3);
  if (!data) return png;
  png.rgb.assign(data, data + static_cast<std::size_t>(png.width) * png.height * 3);
  stbi_image_free(data);
  png.ok = true;
  return png;
}

// pixels within `tolerance` of (r, g, b) in every channel
inline int CountColor(const PngFile& png, int r, int g, int b, int tolerance = 24) {
  int n = 0;
  for (std::size_t i = 0; i + 2 < png.rgb.size(); i += 3)
    n += std::abs(png.rgb[i] - r) <= tolerance && std::abs(png.rgb[i + 1] - g) <= tolerance &&
         std::abs(png.rgb[i + 2] - b) <= tolerance;
  return n;
}

}  // namespace hst::cli_test
