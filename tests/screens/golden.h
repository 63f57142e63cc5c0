// Golden screenshots: tests/golden/<name>.png with a sidecar <name>.json recording the renderer
// (GL_RENDERER, GL_VERSION), the font and the tolerances it was made with.
//
//   HST_UPDATE_GOLDENS=1 ctest -R screens    writes the actual images as the new goldens (into the
//                                            source tree); refused when CI=true
//
// On a mismatch the test writes <name>.actual.png, <name>.golden.png and <name>.heat.png into
// the build's test-output folder and prints their paths with the numbers per region.
#pragma once

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>

#include "tests/screens/image_compare.h"

namespace hst::test {

// clang-format off
struct RenderInfo {
  std::string gl_renderer;                   // e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string gl_version;                    // e.g. "4.5 (Compatibility Profile) Mesa 22.3.6"
  std::string font;                          // TTF path, or "built-in"
  std::uint64_t font_digest = 0;             // FNV-1a of the TTF
};
// clang-format on

::testing::AssertionResult MatchesGolden(const std::string& name, const cv::Mat& actual_bgr,
                                         const ComparePolicy& policy, const RenderInfo& info);

// where failure images go (created on demand)
std::string TestOutputDir();
// tests/golden/<name>.png
std::string GoldenPath(const std::string& name);

}  // namespace hst::test
