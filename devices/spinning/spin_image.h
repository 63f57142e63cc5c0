// A plain 8-bit image (no OpenCV in hst_spin's interface): what the top camera renders, what a
// panel uploads as a texture, what the report writes as PNG.
#pragma once

#include <cstdint>
#include <vector>

namespace hst::spin {

// clang-format off
struct Image {
  int width = 0;                       // pixels
  int height = 0;                      // pixels
  int channels = 0;                    // 1 (grey) or 3 (RGB)
  std::vector<std::uint8_t> pixels;    // rows top-down, channels interleaved (width*height*channels)
  bool empty() const { return pixels.empty(); }
};
// clang-format on

}  // namespace hst::spin
