// Writing screenshots: PNG through stb_image_write (libstb), atomically (temp file + rename).
#pragma once

#include <string>

#include "app/platform.h"

namespace hst::app {

// false with *error filled when the file cannot be written
bool WritePng(const std::string& path, const Image& image, std::string* error);

}  // namespace hst::app
