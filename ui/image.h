// An RGBA picture in memory: what a screenshot or an off-screen figure render returns. It lives in
// ui/ because ui renders figures and may not include app/; app::Image is this type.
#pragma once

#include <cstdint>
#include <vector>

namespace hst::ui {

// clang-format off
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;            // rows top-down, 4 bytes per pixel   (width x height x 4)
};
// clang-format on

}  // namespace hst::ui
