// Simple line plots for the study report, drawn with OpenCV (axes, nice ticks, legend).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "devices/spinning/spin_image.h"

namespace hst::spin {

// clang-format off
struct PlotSeries {
  std::string name;                     // legend text; empty = not in the legend
  std::vector<double> x, y;             // same length; NaN breaks the line
  std::array<int, 3> rgb{0, 114, 178};  // colour
  int thickness = 2;                    // pixels
  bool markers = false;                 // a dot on every point
};

struct PlotPanel {
  std::string title;
  std::string x_label, y_label;
  std::vector<PlotSeries> series;
  std::vector<double> h_lines;          // dashed horizontal reference lines (targets)
};
// clang-format on

// the Okabe-Ito colour-blind-safe palette, by index (wraps)
std::array<int, 3> PlotColour(int index);

// draw panels side by side in a grid of `columns`, each panel_w x panel_h pixels
Image DrawPlots(const std::vector<PlotPanel>& panels, int columns, int panel_w = 560, int panel_h = 360);

// "nice" tick positions covering [lo, hi] with about `count` ticks (1-2-5 steps)
std::vector<double> NiceTicks(double lo, double hi, int count);

}  // namespace hst::spin
