// Writing screenshots and figures: PNG through stb_image_write (libstb), atomically (temp file +
// rename). In ui/ so panels can export what they draw (ui/figure_render.h).
#pragma once

#include <string>

#include "ui/image.h"

namespace hst::ui {

// false with *error filled when the file cannot be written
bool WritePng(const std::string& path, const Image& image, std::string* error);

}  // namespace hst::ui
