// Index of this file:
// [SECTION] colours
// [SECTION] recorded series
// [SECTION] Begin and the series calls
// [SECTION] layout: ranges, ticks, margins
// [SECTION] drawing: axes, series, legend, hover
// [SECTION] End

#include "ui/widget_plot.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "ui/test_hooks.h"

namespace hst::ui::plot {

//---------------- [SECTION] colours ----------------

ImU32 RoleColor(Role role) {
  switch (role) {
    case Role::kTeacher: return palette::kSkyBlue;
    case Role::kTrainee: return palette::kVermillion;
    case Role::kModel: return palette::kBluishGreen;
    case Role::kReference: return palette::kYellow;
    case Role::kDemo: return palette::kGrey;
    case Role::kAuto: break;
  }
  return palette::kOrange;
}

ImU32 AutoColor(int i) {
  // the palette minus the role colours first, then the rest
  constexpr ImU32 kOrder[] = {palette::kOrange, palette::kReddishPurple, palette::kBlue, palette::kSkyBlue,
                              palette::kBluishGreen, palette::kYellow, palette::kVermillion};
  return kOrder[static_cast<size_t>(i) % std::size(kOrder)];
}

ImU32 WithAlpha(ImU32 c, float alpha) {
  const auto a = static_cast<ImU32>(std::clamp(alpha, 0.0f, 1.0f) * 255.0f + 0.5f);
  return (c & ~IM_COL32_A_MASK) | (a << IM_COL32_A_SHIFT);
}

namespace {

// chrome colours (not data): fixed, so goldens do not depend on the ImGui theme's details
constexpr ImU32 kPlotBg = IM_COL32(20, 22, 26, 255);
constexpr ImU32 kFrameBorder = IM_COL32(255, 255, 255, 70);
constexpr ImU32 kGrid = IM_COL32(255, 255, 255, 22);
constexpr ImU32 kTickMark = IM_COL32(255, 255, 255, 110);
constexpr ImU32 kTickText = IM_COL32(200, 202, 206, 255);
constexpr ImU32 kCrosshair = IM_COL32(255, 255, 255, 90);
constexpr ImU32 kLegendBg = IM_COL32(12, 13, 16, 210);
constexpr ImU32 kHiddenText = IM_COL32(120, 122, 126, 255);

// vertices one window's draw list may hold with 16-bit indices, minus room for the chrome
constexpr int kVertexBudget = 60000;

//---------------- [SECTION] recorded series ----------------

enum class Kind { kLine, kPolygon, kMarkers, kBars, kBand, kHLine, kVLine, kText };

struct Series {
  Kind kind = Kind::kLine;
  std::string label;          // full label ("##..." = not in the legend)
  ImU32 color = 0;            // resolved colour (opaque)
  float thickness = 1.5f;
  bool dashed = false;
  Marker shape = Marker::kCircle;
  float size = 3.5f;
  double width = 0.0;         // bar width
  double baseline = 0.0;      // bar baseline (NaN = bottom)
  float alpha = 1.0f;         // fill alpha for bars and bands
  size_t x = 0, y = 0, y2 = 0;  // offsets of the columns in Plot::data
  int n = 0;
  bool x_sorted = true;
  ImVec2 offset;              // text offset
  std::string text;
};

struct LegendEntry {
  std::string label;
  ImU32 color = 0;
  ImGuiID id = 0;             // storage key of its visibility
  ImVec2 min, max;            // its rectangle once laid out
};

struct Plot {
  bool active = false;
  PlotSpec spec;
  std::string automation;     // copy of spec.automation_name
  std::string title, x_label, y_label;
  ImVec2 frame_min, frame_max;  // the whole widget
  bool pressed = false;       // the canvas button was clicked (released over it) this frame
  bool hovered = false;
  int auto_colors = 0;        // auto colours handed out so far
  std::vector<double> data;   // every recorded column, back to back
  std::vector<Series> series;
  std::vector<LegendEntry> legend;
};

// the plot being built between Begin and End (one at a time, like ImGui's own widgets' scratch)
Plot g_plot;

std::string DisplayLabel(const std::string& label) {
  const size_t hash = label.find("##");
  return hash == std::string::npos ? label : label.substr(0, hash);
}

bool InLegend(const std::string& label) { return label.rfind("##", 0) != 0; }

LegendEntry* FindEntry(const std::string& label) {
  for (LegendEntry& e : g_plot.legend)
    if (e.label == label) return &e;
  return nullptr;
}

// colour of a new series: explicit, by role, shared with an earlier series of the same label, or
// the next automatic one
ImU32 ResolveColor(const std::string& label, ImU32 color, Role role) {
  if (color != 0) return color;
  if (role != Role::kAuto) return RoleColor(role);
  for (const Series& s : g_plot.series)
    if (s.label == label) return s.color;
  return AutoColor(g_plot.auto_colors++);
}

size_t Push(const double* v, int n) {
  const size_t at = g_plot.data.size();
  g_plot.data.insert(g_plot.data.end(), v, v + std::max(0, n));
  return at;
}

Series& Add(Kind kind, const char* label, ImU32 color, Role role) {
  HST_ASSERT(g_plot.active && "plot series calls go between plot::Begin and plot::End");
  Series s;
  s.kind = kind;
  s.label = label ? label : "##";
  s.color = ResolveColor(s.label, color, role);
  g_plot.series.push_back(std::move(s));
  Series& added = g_plot.series.back();
  if (kind != Kind::kText && InLegend(added.label) && !FindEntry(added.label)) {
    LegendEntry e;
    e.label = added.label;
    e.color = added.color;
    e.id = ImGui::GetID(added.label.c_str());
    g_plot.legend.push_back(e);
  }
  return added;
}

bool Sorted(const double* xs, int n) {
  for (int i = 1; i < n; ++i)
    if (xs[i] < xs[i - 1]) return false;
  return true;
}

bool IsShown(const std::string& label) {
  if (!InLegend(label)) return true;
  const LegendEntry* e = FindEntry(label);
  return !e || ImGui::GetStateStorage()->GetBool(e->id, true);
}

}  // namespace

//---------------- [SECTION] Begin and the series calls ----------------

bool Begin(const char* id, ImVec2 size, const PlotSpec& spec) {
  HST_ASSERT(!g_plot.active && "plot::Begin inside another plot: call plot::End first");
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  if (size.x <= 0) size.x = std::max(avail.x + size.x, 32.0f);
  if (size.y <= 0) size.y = std::max(avail.y + size.y, 32.0f);
  size = ImVec2(std::floor(size.x), std::floor(size.y));

  // a child window per plot: its own draw list, so its own vertex budget
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  const bool open = ImGui::BeginChild(id, size, false,
                                      ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse |
                                          ImGuiWindowFlags_NoBackground);
  ImGui::PopStyleVar();
  if (!open) {
    ImGui::EndChild();
    return false;
  }
  // reset, keeping the vectors' capacity from the previous plot
  g_plot.data.clear();
  g_plot.series.clear();
  g_plot.legend.clear();
  g_plot.auto_colors = 0;
  g_plot.active = true;
  g_plot.spec = spec;
  g_plot.automation = spec.automation_name ? spec.automation_name : "";
  g_plot.title = spec.title ? spec.title : "";
  g_plot.x_label = spec.x.label ? spec.x.label : "";
  g_plot.y_label = spec.y.label ? spec.y.label : "";
  g_plot.spec.automation_name = g_plot.spec.title = g_plot.spec.x.label = g_plot.spec.y.label = nullptr;

  // the plot is one item: hover, clicks (legend) and the registry treat it like a button
  g_plot.pressed = ImGui::InvisibleButton("##canvas", size);
  g_plot.hovered = ImGui::IsItemHovered();
  g_plot.frame_min = ImGui::GetItemRectMin();
  g_plot.frame_max = ImGui::GetItemRectMax();
  if (!g_plot.automation.empty()) Expose(g_plot.automation);
  return true;
}

void Line(const char* label, const double* xs, const double* ys, int n, const LineStyle& style) {
  Series& s = Add(Kind::kLine, label, style.color, style.role);
  s.thickness = style.thickness;
  s.n = n;
  s.x = Push(xs, n);
  s.y = Push(ys, n);
  s.x_sorted = Sorted(xs, n);
}

void Polygon(const char* label, const double* xs, const double* ys, int n, const LineStyle& style) {
  Line(label, xs, ys, n, style);
  g_plot.series.back().kind = Kind::kPolygon;
}

void Markers(const char* label, const double* xs, const double* ys, int n, const MarkerStyle& style) {
  Series& s = Add(Kind::kMarkers, label, style.color, style.role);
  s.shape = style.shape;
  s.size = style.size;
  s.n = n;
  s.x = Push(xs, n);
  s.y = Push(ys, n);
  s.x_sorted = Sorted(xs, n);
}

void Bars(const char* label, const double* xs, const double* ys, int n, double width, const BarStyle& style) {
  Series& s = Add(Kind::kBars, label, style.color, style.role);
  s.width = width;
  s.baseline = style.baseline;
  s.alpha = style.alpha;
  s.n = n;
  s.x = Push(xs, n);
  s.y = Push(ys, n);
  s.x_sorted = Sorted(xs, n);
}

void Band(const char* label, const double* xs, const double* lo, const double* hi, int n, const BandStyle& style) {
  Series& s = Add(Kind::kBand, label, style.color, style.role);
  s.alpha = style.alpha;
  s.n = n;
  s.x = Push(xs, n);
  s.y = Push(lo, n);
  s.y2 = Push(hi, n);
  s.x_sorted = Sorted(xs, n);
}

void HLine(const char* label, double y, const LineStyle& style) {
  Series& s = Add(Kind::kHLine, label, style.color, style.role);
  s.thickness = style.thickness;
  s.dashed = style.dashed;
  s.n = 1;
  s.y = Push(&y, 1);
}

void VLine(const char* label, double x, const LineStyle& style) {
  Series& s = Add(Kind::kVLine, label, style.color, style.role);
  s.thickness = style.thickness;
  s.dashed = style.dashed;
  s.n = 1;
  s.x = Push(&x, 1);
}

void Text(double x, double y, const char* text, ImVec2 offset_px, ImU32 color) {
  Series& s = Add(Kind::kText, "##text", color ? color : kTickText, Role::kAuto);
  s.n = 1;
  s.x = Push(&x, 1);
  s.y = Push(&y, 1);
  s.offset = offset_px;
  s.text = text ? text : "";
}

namespace {

//---------------- [SECTION] layout: ranges, ticks, margins ----------------

const double* Col(size_t offset) { return g_plot.data.data() + offset; }

// data ranges over every series (hidden ones too: toggling must not move the axes)
void DataRanges(Range* x, Range* y) {
  std::vector<double> xs, ys;
  for (const Series& s : g_plot.series) {
    switch (s.kind) {
      case Kind::kLine:
      case Kind::kPolygon:
      case Kind::kMarkers:
        xs.insert(xs.end(), Col(s.x), Col(s.x) + s.n);
        ys.insert(ys.end(), Col(s.y), Col(s.y) + s.n);
        break;
      case Kind::kBars:
        for (int i = 0; i < s.n; ++i) {
          xs.push_back(Col(s.x)[i] - 0.5 * s.width);
          xs.push_back(Col(s.x)[i] + 0.5 * s.width);
        }
        ys.insert(ys.end(), Col(s.y), Col(s.y) + s.n);
        if (std::isfinite(s.baseline)) ys.push_back(s.baseline);
        break;
      case Kind::kBand:
        xs.insert(xs.end(), Col(s.x), Col(s.x) + s.n);
        ys.insert(ys.end(), Col(s.y), Col(s.y) + s.n);
        ys.insert(ys.end(), Col(s.y2), Col(s.y2) + s.n);
        break;
      case Kind::kHLine: ys.push_back(Col(s.y)[0]); break;
      case Kind::kVLine: xs.push_back(Col(s.x)[0]); break;
      case Kind::kText: break;
    }
  }
  const PlotSpec& spec = g_plot.spec;
  *x = spec.x.fixed ? Widen(spec.x.range) : FitValues(xs.data(), static_cast<int>(xs.size()), spec.x.pad);
  *y = spec.y.fixed ? Widen(spec.y.range) : FitValues(ys.data(), static_cast<int>(ys.size()), spec.y.pad);
}

float MaxLabelWidth(const Ticks& t) {
  float w = 0;
  for (double v : t.major) w = std::max(w, ImGui::CalcTextSize(FormatTick(v, t.step).c_str()).x);
  return w;
}

struct Layout {
  Transform tf;        // data rectangle and ranges
  Ticks x_ticks, y_ticks;
  float font = 13;     // font size, px
};

Layout ComputeLayout() {
  Layout L;
  L.font = ImGui::GetFontSize();
  const float pad = std::floor(L.font * 0.4f);
  Range xr, yr;
  DataRanges(&xr, &yr);

  // vertical space: title row (also holds the y label), x tick labels, x label
  const bool top_row = !g_plot.title.empty() || !g_plot.y_label.empty();
  const float top = top_row ? L.font + 2 * pad : pad + L.font * 0.5f;
  const float bottom = pad + L.font + pad + (g_plot.x_label.empty() ? 0 : L.font + pad);
  const float height = std::max(8.0f, (g_plot.frame_max.y - g_plot.frame_min.y) - top - bottom);

  // the y labels' width sets the left margin; equal aspect can change the y range, so measure twice
  const auto y_ticks_for = [&](Range r) { return NiceTicks(r, std::clamp(static_cast<int>(height / (2.6f * L.font)), 2, 10), g_plot.spec.y.integer); };
  float left = pad + MaxLabelWidth(y_ticks_for(yr)) + pad + 4;
  const float right = pad + L.font * 0.5f;
  float width = std::max(8.0f, (g_plot.frame_max.x - g_plot.frame_min.x) - left - right);
  if (g_plot.spec.equal_aspect) {
    EqualAspect(&xr, &yr, width, height);
    left = pad + MaxLabelWidth(y_ticks_for(yr)) + pad + 4;
    width = std::max(8.0f, (g_plot.frame_max.x - g_plot.frame_min.x) - left - right);
    EqualAspect(&xr, &yr, width, height);
  }
  L.y_ticks = y_ticks_for(yr);
  // x ticks: as many as fit with a gap of two characters between labels
  Ticks xt = NiceTicks(xr, 8, g_plot.spec.x.integer);
  const float label_w = MaxLabelWidth(xt) + 2 * L.font;
  xt = NiceTicks(xr, std::clamp(static_cast<int>(width / label_w), 2, 10), g_plot.spec.x.integer);
  L.x_ticks = xt;

  // whole pixels for the data rectangle: crisp frame and grid
  L.tf.x = xr;
  L.tf.y = yr;
  L.tf.px.x0 = std::floor(g_plot.frame_min.x + left);
  L.tf.px.y0 = std::floor(g_plot.frame_min.y + top);
  L.tf.px.x1 = std::floor(L.tf.px.x0 + width);
  L.tf.px.y1 = std::floor(L.tf.px.y0 + height);
  return L;
}

//---------------- [SECTION] drawing: axes, series, legend, hover ----------------

// a 1-px line on pixel centres (no blur across two pixel rows)
float Crisp(float v) { return std::floor(v) + 0.5f; }

void DashedLine(ImDrawList* dl, ImVec2 a, ImVec2 b, ImU32 col, float thickness) {
  const float len = std::hypot(b.x - a.x, b.y - a.y);
  if (len <= 0) return;
  const ImVec2 d((b.x - a.x) / len, (b.y - a.y) / len);
  constexpr float kOn = 6.0f, kOff = 4.0f;
  for (float t = 0; t < len; t += kOn + kOff) {
    const float e = std::min(t + kOn, len);
    dl->AddLine(ImVec2(a.x + d.x * t, a.y + d.y * t), ImVec2(a.x + d.x * e, a.y + d.y * e), col, thickness);
  }
}

void DrawAxes(ImDrawList* dl, const Layout& L) {
  const PixelRect& r = L.tf.px;
  dl->AddRectFilled(ImVec2(r.x0, r.y0), ImVec2(r.x1, r.y1), kPlotBg);
  const float major = std::floor(L.font * 0.4f), minor = std::floor(L.font * 0.22f);
  // grid and ticks
  for (double v : L.x_ticks.major) {
    const float x = Crisp(DataToPixelX(L.tf, v));
    dl->AddLine(ImVec2(x, r.y0), ImVec2(x, r.y1), kGrid);
    dl->AddLine(ImVec2(x, r.y1), ImVec2(x, r.y1 + major), kTickMark);
    const std::string s = FormatTick(v, L.x_ticks.step);
    const float w = ImGui::CalcTextSize(s.c_str()).x;
    dl->AddText(ImVec2(std::round(x - 0.5f * w), r.y1 + major + 1), kTickText, s.c_str());
  }
  for (double v : L.x_ticks.minor) {
    const float x = Crisp(DataToPixelX(L.tf, v));
    if (x > r.x0 && x < r.x1) dl->AddLine(ImVec2(x, r.y1), ImVec2(x, r.y1 + minor), kTickMark);
  }
  for (double v : L.y_ticks.major) {
    const float y = Crisp(DataToPixelY(L.tf, v));
    dl->AddLine(ImVec2(r.x0, y), ImVec2(r.x1, y), kGrid);
    dl->AddLine(ImVec2(r.x0 - major, y), ImVec2(r.x0, y), kTickMark);
    const std::string s = FormatTick(v, L.y_ticks.step);
    const ImVec2 ts = ImGui::CalcTextSize(s.c_str());
    dl->AddText(ImVec2(std::round(r.x0 - major - 3 - ts.x), std::round(y - 0.5f * ts.y)), kTickText, s.c_str());
  }
  for (double v : L.y_ticks.minor) {
    const float y = Crisp(DataToPixelY(L.tf, v));
    if (y > r.y0 && y < r.y1) dl->AddLine(ImVec2(r.x0 - minor, y), ImVec2(r.x0, y), kTickMark);
  }
  dl->AddRect(ImVec2(r.x0, r.y0), ImVec2(r.x1 + 1, r.y1 + 1), kFrameBorder);

  // titles: the y label top-left over the axis, the plot title centred, the x label centred below
  const ImU32 text = ImGui::GetColorU32(ImGuiCol_Text);
  const float pad = std::floor(L.font * 0.4f);
  if (!g_plot.y_label.empty())
    dl->AddText(ImVec2(g_plot.frame_min.x + pad, g_plot.frame_min.y + pad), kTickText, g_plot.y_label.c_str());
  if (!g_plot.title.empty()) {
    // centred over the data, but never over the y label
    const float w = ImGui::CalcTextSize(g_plot.title.c_str()).x;
    const float after_label = g_plot.y_label.empty()
                                  ? g_plot.frame_min.x
                                  : g_plot.frame_min.x + pad + ImGui::CalcTextSize(g_plot.y_label.c_str()).x + L.font;
    const float x = std::max(std::round(0.5f * (r.x0 + r.x1 - w)), std::round(after_label));
    dl->AddText(ImVec2(x, g_plot.frame_min.y + pad), text, g_plot.title.c_str());
  }
  if (!g_plot.x_label.empty()) {
    const float w = ImGui::CalcTextSize(g_plot.x_label.c_str()).x;
    dl->AddText(ImVec2(std::round(0.5f * (r.x0 + r.x1 - w)), r.y1 + major + 1 + L.font + pad), kTickText,
                g_plot.x_label.c_str());
  }
}

// vertices still free in this plot's draw list
int VertexRoom(ImDrawList* dl) { return kVertexBudget - dl->VtxBuffer.Size; }

// pixel points of a line series after decimation, within the vertex room (4 per point covers
// ImGui's thick anti-aliased lines); false when even a coarse version does not fit
bool LinePoints(ImDrawList* dl, const Series& s, const Layout& L, std::vector<ImVec2>* pts) {
  const double* xs = Col(s.x);
  const double* ys = Col(s.y);
  int columns = std::max(1, static_cast<int>(L.tf.px.width()));
  for (;;) {
    pts->clear();
    if (s.x_sorted && s.kind == Kind::kLine) {
      for (int i : DecimateMinMax(xs, ys, s.n, L.tf.x, columns))
        pts->emplace_back(DataToPixelX(L.tf, xs[i]), DataToPixelY(L.tf, ys[i]));
    } else {
      for (int i = 0; i < s.n; ++i)
        if (std::isfinite(xs[i]) && std::isfinite(ys[i]))
          pts->emplace_back(DataToPixelX(L.tf, xs[i]), DataToPixelY(L.tf, ys[i]));
    }
    const int need = 4 * static_cast<int>(pts->size()) + 8;
    if (need <= VertexRoom(dl)) return true;
    if (!s.x_sorted || s.kind != Kind::kLine || columns <= 8) return false;
    columns /= 2;
  }
}

void DrawMarker(ImDrawList* dl, ImVec2 p, Marker shape, float r, ImU32 col) {
  switch (shape) {
    case Marker::kCircle: dl->AddCircleFilled(p, r, col, 12); break;
    case Marker::kSquare: dl->AddRectFilled(ImVec2(p.x - r, p.y - r), ImVec2(p.x + r, p.y + r), col); break;
    case Marker::kDiamond:
      dl->AddQuadFilled(ImVec2(p.x, p.y - r * 1.4f), ImVec2(p.x + r * 1.4f, p.y), ImVec2(p.x, p.y + r * 1.4f),
                        ImVec2(p.x - r * 1.4f, p.y), col);
      break;
    case Marker::kCross:
      dl->AddLine(ImVec2(p.x - r, p.y - r), ImVec2(p.x + r, p.y + r), col, 1.5f);
      dl->AddLine(ImVec2(p.x - r, p.y + r), ImVec2(p.x + r, p.y - r), col, 1.5f);
      break;
  }
}

// draws one series; extends *box with its pixel bounding box; false when it was skipped for lack
// of vertex room
bool DrawSeries(ImDrawList* dl, const Series& s, const Layout& L, ImVec2* box_min, ImVec2* box_max) {
  const PixelRect& r = L.tf.px;
  const auto grow = [&](ImVec2 p) {
    box_min->x = std::min(box_min->x, p.x);
    box_min->y = std::min(box_min->y, p.y);
    box_max->x = std::max(box_max->x, p.x);
    box_max->y = std::max(box_max->y, p.y);
  };
  switch (s.kind) {
    case Kind::kLine:
    case Kind::kPolygon: {
      std::vector<ImVec2> pts;
      if (!LinePoints(dl, s, L, &pts)) return false;
      for (const ImVec2& p : pts) grow(p);
      const ImDrawFlags flags = s.kind == Kind::kPolygon ? ImDrawFlags_Closed : ImDrawFlags_None;
      if (pts.size() >= 2) dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), s.color, flags, s.thickness);
      return true;
    }
    case Kind::kMarkers: {
      if (s.n * 30 > VertexRoom(dl)) return false;
      for (int i = 0; i < s.n; ++i) {
        const double x = Col(s.x)[i], y = Col(s.y)[i];
        if (!std::isfinite(x) || !std::isfinite(y)) continue;
        const ImVec2 p(DataToPixelX(L.tf, x), DataToPixelY(L.tf, y));
        grow(p);
        DrawMarker(dl, p, s.shape, s.size, s.color);
      }
      return true;
    }
    case Kind::kBars: {
      if (s.n * 4 > VertexRoom(dl)) return false;
      const ImU32 col = WithAlpha(s.color, s.alpha);
      const float base = std::isfinite(s.baseline) ? std::round(DataToPixelY(L.tf, s.baseline)) : r.y1;
      for (int i = 0; i < s.n; ++i) {
        const double x = Col(s.x)[i], y = Col(s.y)[i];
        if (!std::isfinite(x) || !std::isfinite(y)) continue;
        // whole pixels, and at least a one-pixel gap between neighbours
        const float x0 = std::round(DataToPixelX(L.tf, x - 0.5 * s.width)) + 1;
        const float x1 = std::max(x0 + 1, std::round(DataToPixelX(L.tf, x + 0.5 * s.width)));
        const float yv = std::round(DataToPixelY(L.tf, y));
        const ImVec2 a(x0, std::min(yv, base)), b(x1, std::max(yv, base));
        dl->AddRectFilled(a, b, col);
        grow(a);
        grow(b);
      }
      return true;
    }
    case Kind::kBand: {
      const BandPoints b = DecimateBand(Col(s.x), Col(s.y), Col(s.y2), s.n, L.tf.x,
                                        std::max(1, static_cast<int>(r.width())));
      const int n = static_cast<int>(b.x.size());
      if (n < 2) return true;
      if (2 * n > VertexRoom(dl)) return false;
      // one triangle strip (lo_i, hi_i) pairs: no overlapping anti-aliasing fringes, no seams
      const ImU32 col = WithAlpha(s.color, s.alpha);
      const ImVec2 uv = ImGui::GetFontTexUvWhitePixel();
      dl->PrimReserve(6 * (n - 1), 2 * n);
      const auto base = static_cast<unsigned int>(dl->_VtxCurrentIdx);
      for (int i = 0; i < n; ++i) {
        const float x = DataToPixelX(L.tf, b.x[i]);
        const ImVec2 lo(x, DataToPixelY(L.tf, b.lo[i])), hi(x, DataToPixelY(L.tf, b.hi[i]));
        dl->PrimWriteVtx(lo, uv, col);
        dl->PrimWriteVtx(hi, uv, col);
        grow(lo);
        grow(hi);
      }
      for (int i = 0; i + 1 < n; ++i) {
        const auto k = static_cast<ImDrawIdx>(base + 2 * i);
        dl->PrimWriteIdx(k);
        dl->PrimWriteIdx(static_cast<ImDrawIdx>(k + 1));
        dl->PrimWriteIdx(static_cast<ImDrawIdx>(k + 3));
        dl->PrimWriteIdx(k);
        dl->PrimWriteIdx(static_cast<ImDrawIdx>(k + 3));
        dl->PrimWriteIdx(static_cast<ImDrawIdx>(k + 2));
      }
      return true;
    }
    case Kind::kHLine: {
      const float y = Crisp(DataToPixelY(L.tf, Col(s.y)[0]));
      const ImVec2 a(r.x0, y), b(r.x1, y);
      if (s.dashed) DashedLine(dl, a, b, s.color, s.thickness);
      else dl->AddLine(a, b, s.color, s.thickness);
      grow(a);
      grow(b);
      return true;
    }
    case Kind::kVLine: {
      const float x = Crisp(DataToPixelX(L.tf, Col(s.x)[0]));
      const ImVec2 a(x, r.y0), b(x, r.y1);
      if (s.dashed) DashedLine(dl, a, b, s.color, s.thickness);
      else dl->AddLine(a, b, s.color, s.thickness);
      grow(a);
      grow(b);
      return true;
    }
    case Kind::kText: {
      const ImVec2 p(std::round(DataToPixelX(L.tf, Col(s.x)[0]) + s.offset.x),
                     std::round(DataToPixelY(L.tf, Col(s.y)[0]) + s.offset.y - ImGui::GetFontSize()));
      dl->AddText(p, s.color, s.text.c_str());
      return true;
    }
  }
  return true;
}

// lay out the legend in the top-right corner of the data area; a click on an entry toggles it
void LayoutLegend(const Layout& L) {
  const float pad = std::floor(L.font * 0.35f);
  const float swatch = std::floor(L.font * 0.9f);
  float w = 0;
  for (const LegendEntry& e : g_plot.legend) w = std::max(w, ImGui::CalcTextSize(DisplayLabel(e.label).c_str()).x);
  const float row = std::floor(L.font + pad);
  const float x1 = L.tf.px.x1 - pad, x0 = std::floor(x1 - (pad + swatch + pad + w + pad));
  float y = L.tf.px.y0 + pad;
  for (LegendEntry& e : g_plot.legend) {
    e.min = ImVec2(x0, y);
    e.max = ImVec2(x1, y + row);
    y += row;
  }
}

void DrawLegend(ImDrawList* dl, const Layout& L) {
  if (g_plot.legend.empty()) return;
  const float pad = std::floor(L.font * 0.35f);
  const float swatch = std::floor(L.font * 0.9f);
  dl->AddRectFilled(ImVec2(g_plot.legend.front().min.x, g_plot.legend.front().min.y - pad * 0.5f),
                    ImVec2(g_plot.legend.back().max.x, g_plot.legend.back().max.y + pad * 0.5f), kLegendBg, 3.0f);
  for (const LegendEntry& e : g_plot.legend) {
    const bool shown = IsShown(e.label);
    const float cy = std::floor(0.5f * (e.min.y + e.max.y));
    const ImVec2 s0(e.min.x + pad, cy - std::floor(swatch * 0.25f)), s1(e.min.x + pad + swatch, cy + std::floor(swatch * 0.25f) + 1);
    if (shown) dl->AddRectFilled(s0, s1, e.color);
    else dl->AddRect(s0, s1, e.color);
    dl->AddText(ImVec2(s1.x + pad, std::round(cy - 0.5f * L.font)), shown ? kTickText : kHiddenText,
                DisplayLabel(e.label).c_str());
  }
}

void DrawHover(ImDrawList* dl, const Layout& L) {
  const ImVec2 m = ImGui::GetIO().MousePos;
  const PixelRect& r = L.tf.px;
  if (!g_plot.hovered || m.x < r.x0 || m.x > r.x1 || m.y < r.y0 || m.y > r.y1) return;
  for (const LegendEntry& e : g_plot.legend)
    if (m.x >= e.min.x && m.x < e.max.x && m.y >= e.min.y && m.y < e.max.y) return;  // over the legend
  const float cx = Crisp(m.x);
  dl->AddLine(ImVec2(cx, r.y0), ImVec2(cx, r.y1), kCrosshair);
  const double x = PixelToDataX(L.tf, m.x);

  // nearest sample of every visible series with sorted x
  struct Hit {
    const Series* s;
    double x, y;
  };
  std::vector<Hit> hits;
  for (const Series& s : g_plot.series) {
    if (!IsShown(s.label) || !s.x_sorted || s.n == 0) continue;
    if (s.kind != Kind::kLine && s.kind != Kind::kMarkers && s.kind != Kind::kBars) continue;
    const int i = NearestIndex(Col(s.x), s.n, x);
    if (i < 0 || !std::isfinite(Col(s.y)[i])) continue;
    // one readout per label (the demos of a skill share one)
    if (std::any_of(hits.begin(), hits.end(), [&](const Hit& h) { return h.s->label == s.label; })) continue;
    hits.push_back({&s, Col(s.x)[i], Col(s.y)[i]});
    const ImVec2 p(DataToPixelX(L.tf, Col(s.x)[i]), DataToPixelY(L.tf, Col(s.y)[i]));
    dl->AddCircle(p, 4.0f, s.color, 12, 1.5f);
    if (!g_plot.automation.empty())
      ExposeRect(g_plot.automation + ".hover." + DisplayLabel(s.label), ImVec2(p.x - 4, p.y - 4), ImVec2(p.x + 4, p.y + 4));
  }
  ImGui::BeginTooltip();
  const double step = L.x_ticks.step / 10;
  ImGui::Text("%s %s", g_plot.x_label.empty() ? "x" : g_plot.x_label.c_str(), FormatTick(x, step).c_str());
  for (const Hit& h : hits) {
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(h.s->color), "%s", DisplayLabel(h.s->label).c_str());
    ImGui::SameLine();
    ImGui::Text("%s at %s", FormatTick(h.y, L.y_ticks.step / 100).c_str(), FormatTick(h.x, step).c_str());
  }
  ImGui::EndTooltip();
}

}  // namespace

//---------------- [SECTION] End ----------------

void End() {
  HST_ASSERT(g_plot.active && "plot::End without a successful plot::Begin");
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const Layout L = ComputeLayout();
  DrawAxes(dl, L);

  // the legend is laid out first so a click on it toggles what is drawn in this very frame
  if (!g_plot.spec.legend) g_plot.legend.clear();
  LayoutLegend(L);
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  for (const LegendEntry& e : g_plot.legend) {
    if (g_plot.pressed && mouse.x >= e.min.x && mouse.x < e.max.x && mouse.y >= e.min.y && mouse.y < e.max.y) {
      bool* shown = ImGui::GetStateStorage()->GetBoolRef(e.id, true);
      *shown = !*shown;
    }
  }

  // series, clipped to the data area, in submission order
  dl->PushClipRect(ImVec2(L.tf.px.x0, L.tf.px.y0), ImVec2(L.tf.px.x1 + 1, L.tf.px.y1 + 1), true);
  struct Box {
    ImVec2 min{1e9f, 1e9f}, max{-1e9f, -1e9f};
  };
  std::vector<std::pair<std::string, Box>> boxes;
  int skipped = 0;
  for (const Series& s : g_plot.series) {
    if (!IsShown(s.label)) continue;
    Box box;
    if (!DrawSeries(dl, s, L, &box.min, &box.max)) ++skipped;
    if (s.kind == Kind::kText || !InLegend(s.label)) continue;
    auto it = std::find_if(boxes.begin(), boxes.end(), [&](const auto& b) { return b.first == s.label; });
    if (it == boxes.end()) boxes.emplace_back(s.label, box);
    else {
      it->second.min = ImVec2(std::min(it->second.min.x, box.min.x), std::min(it->second.min.y, box.min.y));
      it->second.max = ImVec2(std::max(it->second.max.x, box.max.x), std::max(it->second.max.y, box.max.y));
    }
  }
  dl->PopClipRect();
  if (skipped > 0) {
    const std::string note = std::to_string(skipped) + " series not drawn: too many points";
    dl->AddText(ImVec2(L.tf.px.x0 + 4, L.tf.px.y1 - L.font - 4), palette::kVermillion, note.c_str());
  }

  if (g_plot.spec.legend) DrawLegend(dl, L);
  DrawHover(dl, L);

  // what tests may look at: every series' pixel box and every legend entry
  if (!g_plot.automation.empty() && CurrentRegistry()) {
    for (const auto& [label, box] : boxes)
      if (box.min.x <= box.max.x)
        ExposeRect(g_plot.automation + ".series." + DisplayLabel(label), box.min, box.max, true);
    for (const LegendEntry& e : g_plot.legend)
      ExposeRect(g_plot.automation + ".legend." + DisplayLabel(e.label), e.min, e.max, true);
  }
  g_plot.active = false;
  ImGui::EndChild();
}

void AbandonAfterError() { g_plot.active = false; }

}  // namespace hst::ui::plot
