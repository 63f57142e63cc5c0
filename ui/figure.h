// A chart as plain data: title, axes with units and the series to draw, owned by value so a
// figure can be built once, stored, drawn in a panel with DrawFigure or rendered to a PNG off-screen
// (ui/figure_render.h) and always look the same. Drawn by the plot widget (ui/widget_plot.h).
//
//   FigureSpec f;
//   f.title = "Novice log-likelihood, training phase";
//   f.x = {.label = "novice no.", .integer = true};
//   f.y = {.label = "mean log-likelihood per point"};
//   f.lines.push_back({.label = "eyes open", .x = novices, .y = open});
//   f.references.push_back({.label = "expected likelihood", .y = expected});
//   DrawFigure(f, {0, 300});
#pragma once

#include <imgui.h>

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "ui/widget_plot.h"

namespace hst::ui {

// clang-format off
struct FigureAxis {
  std::string label;                         // title with its unit, e.g. "time (s)"
  bool integer = false;                      // whole-number ticks (novice no., trial, K)
  std::optional<plot::Range> range;          // fixed range; empty = fitted to the data
};

struct FigureLine {
  std::string label;                         // legend text; "##..." keeps it out of the legend
  std::vector<double> x, y;                  // equal lengths; x ascending for the hover readout
  plot::Role role = plot::Role::kAuto;       // colour by meaning (trainee, model, ...)
  ImU32 color = 0;                           // 0 = from the role or the next automatic colour
  float thickness = 2.0f;                    // pixels
};

struct FigureMarkers {
  std::string label;
  std::vector<double> x, y;                  // equal lengths
  plot::Role role = plot::Role::kAuto;
  ImU32 color = 0;
  plot::Marker shape = plot::Marker::kCircle;
  float size = 4.0f;                         // radius, pixels
};

struct FigureBars {
  std::string label;
  std::vector<double> x, y;                  // bar centres and heights, equal lengths
  double width = 0.8;                        // bar width, x data units
  plot::Role role = plot::Role::kAuto;
  ImU32 color = 0;
  double baseline = std::numeric_limits<double>::quiet_NaN();  // bars start here; NaN = plot bottom
  float alpha = 0.85f;                       // fill opacity
};

// a horizontal line across the whole plot: an expected value, a threshold
struct FigureReferenceLine {
  std::string label;
  double y = 0.0;
  plot::Role role = plot::Role::kReference;
  ImU32 color = 0;
  bool dashed = true;
  float thickness = 1.5f;
};

// the shaded area between lo and hi over x (a confidence band, e.g. GMR mean +- 2 sigma)
struct FigureBand {
  std::string label;
  std::vector<double> x, lo, hi;             // equal lengths, x ascending
  plot::Role role = plot::Role::kAuto;
  ImU32 color = 0;
  float alpha = 0.25f;                       // fill opacity
};

// drawn back to front: bands, bars, reference lines, lines, markers
struct FigureSpec {
  std::string title;                         // centred above the plot
  FigureAxis x, y;
  std::vector<FigureBand> bands;
  std::vector<FigureBars> bars;
  std::vector<FigureReferenceLine> references;
  std::vector<FigureLine> lines;
  std::vector<FigureMarkers> markers;
  bool legend = true;
  std::string automation_name;               // registry name of the plot (ui/test_hooks.h); empty = none
};
// clang-format on

// true when every series' columns have equal lengths (what DrawFigure requires)
bool IsWellFormed(const FigureSpec& figure);

// draw the figure as one plot of the given size (<= 0 = the available width/height minus that
// much) in the current ImGui window. Its ImGui id is the automation name, else the title, so two
// figures in one window need different titles or names. Must not be called between plot::Begin
// and plot::End.
void DrawFigure(const FigureSpec& figure, ImVec2 size);

}  // namespace hst::ui
