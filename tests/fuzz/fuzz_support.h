// Shared checks of the fuzz targets: the only failure a parser may report is an InputError whose
// message names the file; anything else (another exception, a crash, a sanitizer report, a
// broken round trip) aborts, and libFuzzer keeps the input that did it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/error.h"

namespace hst::fuzz {

// the name every fuzz target gives its input, so messages can be checked for it
inline constexpr const char* kSourceName = "fuzz-input";

inline std::string_view AsText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// stop the run: libFuzzer reports the input as a crash
[[noreturn]] inline void Fail(const std::string& what) {
  std::fprintf(stderr, "fuzz check failed: %s\n", what.c_str());
  std::abort();
}

inline void Check(bool condition, const char* what) {
  if (!condition) Fail(what);
}

// a rejected input: the message must name the source and say something after it
inline void CheckRejection(const core::InputError& error) {
  const std::string message = error.what();
  if (message.rfind(kSourceName, 0) != 0 || message.size() <= std::string(kSourceName).size() + 2)
    Fail("an InputError does not start with the file name: \"" + message + "\"");
}

}  // namespace hst::fuzz
