// PNG files of the spinning experiment (figures, the marker texture), written atomically through
// core::WriteFileAtomic (a reader sees the old file or the complete new one).
#pragma once

#include <string>

#include "devices/spinning/spin_image.h"

namespace hst::spin {

// PNG-encode and write atomically; throws core::InputError naming the path on failure
void WritePngAtomic(const std::string& path, const Image& image);
// decode a PNG (grey stays grey, colour becomes RGB); throws core::InputError naming the path
Image ReadPng(const std::string& path);

}  // namespace hst::spin
