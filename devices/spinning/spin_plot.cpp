#include "devices/spinning/spin_plot.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "devices/spinning/cv_image.h"

namespace hst::spin {
namespace {

cv::Scalar Bgr(const std::array<int, 3>& rgb) { return cv::Scalar(rgb[2], rgb[1], rgb[0]); }

std::string TickText(double v, double step) {
  char buf[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(buf, sizeof(buf), "%.*f", std::max(0, decimals), std::abs(v) < 1e-12 * step ? 0.0 : v);
  return buf;
}

void DrawPanel(cv::Mat& canvas, const PlotPanel& panel) {
  const int W = canvas.cols, H = canvas.rows;
  const int left = 62, right = 14, top = 30, bottom = 44;
  const cv::Rect area(left, top, W - left - right, H - top - bottom);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const cv::Scalar ink(40, 40, 40), grid(225, 225, 225);

  // data range over every finite point, widened a little and never degenerate
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const PlotSeries& s : panel.series)
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
        x0 = std::min(x0, s.x[i]);
        x1 = std::max(x1, s.x[i]);
        y0 = std::min(y0, s.y[i]);
        y1 = std::max(y1, s.y[i]);
      }
  for (double h : panel.h_lines) {
    y0 = std::min(y0, h);
    y1 = std::max(y1, h);
  }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 - x0 < 1e-12) x0 -= 0.5, x1 += 0.5;
  if (y1 - y0 < 1e-12) y0 -= 0.5, y1 += 0.5;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  auto px = [&](double x, double y) {
    return cv::Point(area.x + static_cast<int>(std::lround((x - x0) / (x1 - x0) * area.width)),
                     area.y + area.height - static_cast<int>(std::lround((y - y0) / (y1 - y0) * area.height)));
  };

  // ticks and grid
  const std::vector<double> xt = NiceTicks(x0, x1, 6), yt = NiceTicks(y0, y1, 5);
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1.0, ys = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double x : xt) {
    const cv::Point p = px(x, y0);
    cv::line(canvas, cv::Point(p.x, area.y), cv::Point(p.x, area.y + area.height), grid, 1);
    const std::string t = TickText(x, xs);
    int base = 0;
    const cv::Size sz = cv::getTextSize(t, font, 0.4, 1, &base);
    cv::putText(canvas, t, cv::Point(p.x - sz.width / 2, area.y + area.height + 16), font, 0.4, ink, 1, cv::LINE_AA);
  }
  for (double y : yt) {
    const cv::Point p = px(x0, y);
    cv::line(canvas, cv::Point(area.x, p.y), cv::Point(area.x + area.width, p.y), grid, 1);
    const std::string t = TickText(y, ys);
    int base = 0;
    const cv::Size sz = cv::getTextSize(t, font, 0.4, 1, &base);
    cv::putText(canvas, t, cv::Point(area.x - sz.width - 6, p.y + 4), font, 0.4, ink, 1, cv::LINE_AA);
  }
  cv::rectangle(canvas, area, ink, 1);

  // reference lines, dashed
  for (double h : panel.h_lines) {
    const int y = px(x0, h).y;
    for (int x = area.x; x < area.x + area.width; x += 12)
      cv::line(canvas, cv::Point(x, y), cv::Point(std::min(x + 6, area.x + area.width), y), cv::Scalar(90, 90, 90), 1);
  }

  // series, clipped to the plot area
  cv::Mat plot = canvas(area);
  for (const PlotSeries& s : panel.series) {
    const cv::Scalar colour = Bgr(s.rgb);
    cv::Point prev;
    bool have = false;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        have = false;
        continue;
      }
      const cv::Point p = px(s.x[i], s.y[i]) - area.tl();
      if (have) cv::line(plot, prev, p, colour, s.thickness, cv::LINE_AA);
      if (s.markers) cv::circle(plot, p, s.thickness + 2, colour, cv::FILLED, cv::LINE_AA);
      prev = p;
      have = true;
    }
  }

  // legend in the corner of the plot area that hides the fewest data points
  int base = 0;
  int legend_w = 0, legend_rows = 0;
  for (const PlotSeries& s : panel.series) {
    if (s.name.empty()) continue;
    legend_w = std::max(legend_w, cv::getTextSize(s.name, font, 0.4, 1, &base).width + 40);
    ++legend_rows;
  }
  if (legend_rows > 0) {
    const int legend_h = 17 * legend_rows + 6;
    const cv::Rect corners[4] = {
        cv::Rect(area.x + area.width - legend_w - 4, area.y + 4, legend_w, legend_h),
        cv::Rect(area.x + 4, area.y + 4, legend_w, legend_h),
        cv::Rect(area.x + area.width - legend_w - 4, area.y + area.height - legend_h - 4, legend_w, legend_h),
        cv::Rect(area.x + 4, area.y + area.height - legend_h - 4, legend_w, legend_h)};
    int best = 0;
    long best_hidden = -1;
    for (int k = 0; k < 4; ++k) {
      long hidden = 0;
      for (const PlotSeries& s : panel.series)
        for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
          if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]) && corners[k].contains(px(s.x[i], s.y[i]))) ++hidden;
      if (best_hidden < 0 || hidden < best_hidden) {
        best_hidden = hidden;
        best = k;
      }
    }
    const cv::Rect box = corners[best];
    cv::rectangle(canvas, box, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(canvas, box, grid, 1);
    int ly = box.y + 15;
    for (const PlotSeries& s : panel.series) {
      if (s.name.empty()) continue;
      cv::line(canvas, cv::Point(box.x + 6, ly - 4), cv::Point(box.x + 26, ly - 4), Bgr(s.rgb), 2, cv::LINE_AA);
      cv::putText(canvas, s.name, cv::Point(box.x + 32, ly), font, 0.4, ink, 1, cv::LINE_AA);
      ly += 17;
    }
  }

  // titles
  cv::putText(canvas, panel.title, cv::Point(area.x, 20), font, 0.5, ink, 1, cv::LINE_AA);
  const cv::Size xl = cv::getTextSize(panel.x_label, font, 0.42, 1, &base);
  cv::putText(canvas, panel.x_label, cv::Point(area.x + (area.width - xl.width) / 2, H - 8), font, 0.42, ink, 1, cv::LINE_AA);
  // the y label rotated: draw it on a strip and turn it
  if (!panel.y_label.empty()) {
    const cv::Size yl = cv::getTextSize(panel.y_label, font, 0.42, 1, &base);
    cv::Mat strip(yl.height + 8, yl.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(strip, panel.y_label, cv::Point(2, yl.height + 2), font, 0.42, ink, 1, cv::LINE_AA);
    cv::Mat turned;
    cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int y = std::max(0, area.y + (area.height - turned.rows) / 2);
    if (turned.rows + y <= H && turned.cols <= left) turned.copyTo(canvas(cv::Rect(2, y, turned.cols, turned.rows)));
  }
}

}  // namespace

std::array<int, 3> PlotColour(int index) {
  static const std::array<int, 3> kPalette[] = {{0, 114, 178}, {213, 94, 0},   {0, 158, 115}, {204, 121, 167},
                                                {230, 159, 0}, {86, 180, 233}, {0, 0, 0},     {240, 228, 66}};
  return kPalette[((index % 8) + 8) % 8];
}

std::vector<double> NiceTicks(double lo, double hi, int count) {
  if (!(hi > lo) || count < 2) return {lo};
  const double raw = (hi - lo) / (count - 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double step = (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * mag;
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) ticks.push_back(t);
  return ticks;
}

Image DrawPlots(const std::vector<PlotPanel>& panels, int columns, int panel_w, int panel_h) {
  columns = std::max(1, std::min(columns, static_cast<int>(panels.size())));
  const int rows = (static_cast<int>(panels.size()) + columns - 1) / columns;
  cv::Mat canvas(std::max(1, rows) * panel_h, columns * panel_w, CV_8UC3, cv::Scalar(255, 255, 255));
  for (size_t i = 0; i < panels.size(); ++i) {
    cv::Mat cell = canvas(cv::Rect(static_cast<int>(i % columns) * panel_w, static_cast<int>(i / columns) * panel_h,
                                   panel_w, panel_h));
    DrawPanel(cell, panels[i]);
  }
  return FromMat(canvas);
}

}  // namespace hst::spin
