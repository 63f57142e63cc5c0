// The plot widget: an immediate-mode 2-D chart with an ImPlot-shaped API (ImPlot is not packaged
// in Debian), drawn with ImDrawList.
//
//   if (plot::Begin("##bic", {0, 240}, {.title = "Model selection",
//                                        .x = {.label = "components K", .integer = true},
//                                        .y = {.label = "BIC"}, .automation_name = "teacher.bic"})) {
//     plot::Line("BIC", ks, bic, n);
//     plot::Markers("K* = 3", &k_best, &bic_best, 1, {.shape = plot::Marker::kDiamond, .size = 6});
//     plot::End();  // fit, ticks, grid, series, legend, hover readout
//   }
//
// Series calls between Begin and End are recorded; End fits the axes to all of them (hidden ones
// too, so toggling a legend entry does not move the axes), lays out margins from the measured
// tick labels and draws. Series with the same label share one legend entry, colour and visibility;
// labels starting with "##" stay out of the legend. Each plot is its own child window, so it has
// its own 64k-vertex budget (Debian's ImGui uses 16-bit indices); long series are decimated per
// pixel column (plot_math.h) and anything that still does not fit is skipped with a note instead
// of tripping ImGui's assertion.
//
// Registry names (test_hooks.h), when automation_name is set: the plot area itself,
// "<name>.series.<label>" (pixel bounding box of the visible series), "<name>.legend.<label>" and,
// while the pointer is over the plot, "<name>.hover.<label>" (the nearest sample's marker).
#pragma once

#include <imgui.h>

#include <cmath>
#include <limits>

#include "ui/plot_math.h"

namespace hst::ui::plot {

// Okabe & Ito's colour-blind-safe palette (Wong, Nature Methods 8:441, 2011); black is replaced by
// a light grey on the dark background
namespace palette {
constexpr ImU32 kOrange = IM_COL32(230, 159, 0, 255);
constexpr ImU32 kSkyBlue = IM_COL32(86, 180, 233, 255);
constexpr ImU32 kBluishGreen = IM_COL32(0, 158, 115, 255);
constexpr ImU32 kYellow = IM_COL32(240, 228, 66, 255);
constexpr ImU32 kBlue = IM_COL32(0, 114, 178, 255);
constexpr ImU32 kVermillion = IM_COL32(213, 94, 0, 255);
constexpr ImU32 kReddishPurple = IM_COL32(204, 121, 167, 255);
constexpr ImU32 kGrey = IM_COL32(170, 170, 170, 255);
}  // namespace palette

// colours fixed by what a series is, so the trainee is the same colour on every screen
enum class Role {
  kAuto,       // next free palette colour (orange, reddish purple, blue, ...)
  kTeacher,    // the expert's demonstrations: sky blue
  kTrainee,    // the trainee's attempts: vermillion
  kModel,      // GMM/GMR output: bluish green
  kReference,  // expected values, thresholds: yellow
  kDemo,       // context data drawn thin and quiet: grey
};
ImU32 RoleColor(Role role);
// the i-th automatic colour
ImU32 AutoColor(int i);
// c with its alpha replaced
ImU32 WithAlpha(ImU32 c, float alpha);

// clang-format off
struct AxisSpec {
  const char* label = nullptr;               // axis title with its unit, e.g. "time (s)"
  bool integer = false;                      // whole-number ticks (K, trial index)
  bool fixed = false;                        // use `range` instead of fitting the data
  Range range;                               // the fixed range
  double pad = 0.05;                         // fitted ranges grow by this fraction on each side
};

struct PlotSpec {
  const char* title = nullptr;               // centred above the plot
  AxisSpec x, y;
  bool equal_aspect = false;                 // one data unit is as long on x as on y (x-y paths)
  bool legend = true;
  const char* automation_name = nullptr;     // registry name of the plot, nullptr = not exposed
};

enum class Marker { kCircle, kSquare, kDiamond, kCross };

struct LineStyle {
  ImU32 color = 0;                           // 0 = from role, else the label's or the next auto colour
  Role role = Role::kAuto;
  float thickness = 1.5f;                    // pixels
  bool dashed = false;                       // reference lines only (HLine, VLine)
};

struct MarkerStyle {
  ImU32 color = 0;
  Role role = Role::kAuto;
  Marker shape = Marker::kCircle;
  float size = 3.5f;                         // radius in pixels
};

struct BarStyle {
  ImU32 color = 0;
  Role role = Role::kAuto;
  double baseline = std::numeric_limits<double>::quiet_NaN();  // bars start here; NaN = plot bottom
  float alpha = 0.85f;
};

struct BandStyle {
  ImU32 color = 0;
  Role role = Role::kAuto;
  float alpha = 0.25f;                       // fill opacity
};
// clang-format on

// start a plot of the given size (<= 0 = the available width/height minus that much); false when
// it is clipped away entirely (then do not call End)
bool Begin(const char* id, ImVec2 size, const PlotSpec& spec = {});

// y(x) as a line; xs should be ascending for decimation and the hover readout
void Line(const char* label, const double* xs, const double* ys, int n, const LineStyle& style = {});
// a closed outline through the points (a 2-D covariance ellipse from core::EllipsePoints)
void Polygon(const char* label, const double* xs, const double* ys, int n, const LineStyle& style = {});
void Markers(const char* label, const double* xs, const double* ys, int n, const MarkerStyle& style = {});
// vertical bars of the given width (data units) centred on xs
void Bars(const char* label, const double* xs, const double* ys, int n, double width, const BarStyle& style = {});
// the area between lo and hi (a confidence band), drawn as one triangle strip
void Band(const char* label, const double* xs, const double* lo, const double* hi, int n,
          const BandStyle& style = {});
// reference lines across the whole plot
void HLine(const char* label, double y, const LineStyle& style = {});
void VLine(const char* label, double x, const LineStyle& style = {});
// a text label at a data point, offset by offset_px (not in the legend)
void Text(double x, double y, const char* text, ImVec2 offset_px = {6, -6}, ImU32 color = 0);

void End();

// forget a plot left open by an exception between Begin and End (App's error recovery)
void AbandonAfterError();

}  // namespace hst::ui::plot
