// Golden-image comparison with per-region tolerances (headless.md 5.7), OpenCV only.
//
//   chrome (everything not in a region): strict, per channel t = 16, at most 0.05% of the pixels
//                                        over it, no shift tolerance (a 1-px layout shift fails)
//   3-D viewports:                       t = 24..32, 0.5%, shift 1: a pixel passes when it lies
//                                        within [erode(golden) - t, dilate(golden) + t] (3x3)
//   masks:                               ignored entirely (the frame-time readout)
// Besides the pixel budget, a region fails when its changed pixels contain a solid 3x3 block:
// renderer noise (anti-aliasing, rounding) is thin and scattered, a real change is a blob. This
// catches a small change (an 8x8 block is 0.006% of 1280x800) that the budget alone would let by.
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace hst::test {

// clang-format off
struct Tolerance {
  int per_channel = 16;                      // a pixel differs when any channel differs by more
  double max_frac = 0.0005;                  // allowed fraction of differing pixels in the region
  int shift = 0;                             // pixels of displacement forgiven (0 = none)
  int block = 3;                             // fail on a solid block x block of changed pixels (0 = off)
};

struct Region {
  std::string name;                          // for messages, e.g. "gallery.scene"
  cv::Rect rect;                             // pixels of the image this tolerance applies to
  Tolerance tolerance;
};

struct ComparePolicy {
  Tolerance chrome;                          // everything outside the regions
  std::vector<Region> regions;               // later regions win where they overlap
  std::vector<Region> masks;                 // not compared at all
};

struct RegionResult {
  std::string name;
  long area = 0;                             // compared pixels
  long bad = 0;                              // pixels over the tolerance
  int max_diff = 0;                          // largest channel difference seen
  bool has_block = false;                    // a solid block of changed pixels was found
  cv::Point block_at;                        // where (top-left of the first one)
  double frac() const { return area ? static_cast<double>(bad) / area : 0.0; }
  bool ok = true;
};

struct CompareResult {
  bool ok = false;
  std::string message;                       // one line per region, with the numbers
  std::vector<RegionResult> regions;         // chrome first
  cv::Mat heat;                              // colour-mapped per-pixel difference (BGR)
};
// clang-format on

// compare two BGR images of the same size; a size mismatch is a failure of its own
CompareResult CompareImages(const cv::Mat& golden, const cv::Mat& actual, const ComparePolicy& policy);

}  // namespace hst::test
