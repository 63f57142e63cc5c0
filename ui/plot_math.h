// The arithmetic of the plot widget, with no ImGui in it: nice tick positions, tick labels, range
// fitting, the data <-> pixel transform and min/max decimation. Pure functions, unit-tested in
// tests/ui/plot_math_test.cpp.
#pragma once

#include <string>
#include <vector>

namespace hst::ui::plot {

// clang-format off
struct Range {
  double lo = 0.0;                           // smallest value shown
  double hi = 1.0;                           // largest value shown (hi > lo once fitted)
  double span() const { return hi - lo; }
  bool Contains(double v) const { return v >= lo && v <= hi; }
};

struct Ticks {
  std::vector<double> major;                 // labelled ticks inside the range, ascending
  std::vector<double> minor;                 // unlabelled ticks between (and around) the major ones
  double step = 1.0;                         // distance between major ticks
};

// pixel rectangle of the data area, screen coordinates (y grows downward)
struct PixelRect {
  float x0 = 0, y0 = 0, x1 = 1, y1 = 1;
  float width() const { return x1 - x0; }
  float height() const { return y1 - y0; }
};

// maps data (x, y) to screen pixels and back; larger y is drawn higher
struct Transform {
  Range x, y;
  PixelRect px;
};
// clang-format on

// Heckbert's "nice number" (Graphics Gems I, 11.2): 1, 2, 5 or 10 times a power of ten near v;
// round = nearest nice number, otherwise the smallest one >= v
double NiceNumber(double v, bool round);

// about target_count nicely spaced ticks inside [r.lo, r.hi]; integer = steps of at least 1 at
// whole numbers (trial index, component count K)
Ticks NiceTicks(Range r, int target_count, bool integer = false);

// the label of tick v at spacing step: as many decimals as the step needs, never "-0";
// scientific notation for very large or very small magnitudes
std::string FormatTick(double v, double step);

// the range covering every finite value of the given series (NaN and inf are ignored), padded by
// pad * span on both sides; an empty input gives [0, 1], a single value v gives v +- max(|v|/10, 0.5)
Range FitRange(const std::vector<const std::vector<double>*>& series, double pad = 0.05);
Range FitValues(const double* values, int n, double pad = 0.05);
// widen a degenerate or inverted range so that hi > lo
Range Widen(Range r);
// merge two ranges (the union)
Range Union(Range a, Range b);

// grow x or y (around its centre) so that one data unit has the same pixel length on both axes
void EqualAspect(Range* x, Range* y, float width_px, float height_px);

float DataToPixelX(const Transform& t, double x);
float DataToPixelY(const Transform& t, double y);
double PixelToDataX(const Transform& t, float px);
double PixelToDataY(const Transform& t, float py);

// decimate a series drawn over x range r into `columns` buckets (normally one per pixel column of
// the plot; fewer when the vertex budget is tight): per bucket keep the
// first, the minimum, the maximum and the last sample (in their original order, each once), so
// spikes and the envelope survive (the M4 scheme); at most 4 points per bucket. Samples outside r
// are kept only as the nearest neighbour on each side, so lines still run to the edge. Returns
// indices into xs/ys, ascending.
// Non-finite samples are dropped. xs must be ascending.
std::vector<int> DecimateMinMax(const double* xs, const double* ys, int n, Range r, int columns);

// the envelope of a shaded band for `columns` buckets over x range r: per bucket the lowest lo and
// the highest hi at the bucket's mean x, so the drawn band never looks narrower than the data.
// Short bands (n <= 2 * columns) pass through; non-finite samples are dropped; xs ascending.
struct BandPoints {
  std::vector<double> x, lo, hi;
};
BandPoints DecimateBand(const double* xs, const double* lo, const double* hi, int n, Range r, int columns);

// index of the sample whose x is nearest to x (xs ascending), -1 when n == 0
int NearestIndex(const double* xs, int n, double x);

}  // namespace hst::ui::plot
