// One FigureSpec shared by the off-screen figure tests and the window helper
// (tests/screens/window_figure_main.cpp), so both paths render the same figure.
#pragma once

#include "ui/figure.h"

namespace hst::test {

// colours no chrome or palette entry uses, so every such pixel belongs to the series
constexpr ImU32 kSampleLineColor = IM_COL32(255, 0, 255, 255);
constexpr ImU32 kSampleReferenceColor = IM_COL32(0, 255, 255, 255);

// the line y = x over a fixed 0..10 square with a solid reference line at y = 5
inline ui::FigureSpec SampleFigure() {
  ui::FigureSpec f;
  f.title = "diagonal";
  f.x = {.label = "x (s)", .range = ui::plot::Range{0, 10}};
  f.y = {.label = "y (m)", .range = ui::plot::Range{0, 10}};
  f.lines.push_back({.label = "y = x", .x = {0, 2.5, 5, 7.5, 10}, .y = {0, 2.5, 5, 7.5, 10},
                     .color = kSampleLineColor, .thickness = 3.0f});
  f.references.push_back(
      {.label = "expected", .y = 5.0, .color = kSampleReferenceColor, .dashed = false, .thickness = 2.0f});
  f.legend = false;
  return f;
}

}  // namespace hst::test
