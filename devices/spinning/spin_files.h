// Files of the spinning experiment (report tables, CSV traces, PNG figures), written atomically:
// a temporary file in the target's folder, flushed, then renamed over the target, so a reader
// sees the old file or the complete new one.
#pragma once

#include <string>
#include <string_view>

#include "devices/spinning/spin_image.h"

namespace hst::spin {

// throws core::InputError naming the path on failure
void WriteTextAtomic(const std::string& path, std::string_view contents);
// PNG-encode and write atomically; throws core::InputError naming the path on failure
void WritePngAtomic(const std::string& path, const Image& image);
// decode a PNG (grey stays grey, colour becomes RGB); throws core::InputError naming the path
Image ReadPng(const std::string& path);

}  // namespace hst::spin
