#include "ui/figure.h"

#include "core/error.h"

namespace hst::ui {

namespace {

bool SameLength(const std::vector<double>& a, const std::vector<double>& b) { return a.size() == b.size(); }

int Count(const std::vector<double>& v) { return static_cast<int>(v.size()); }

plot::AxisSpec AxisOf(const FigureAxis& axis) {
  plot::AxisSpec spec;
  spec.label = axis.label.empty() ? nullptr : axis.label.c_str();
  spec.integer = axis.integer;
  spec.fixed = axis.range.has_value();
  if (axis.range) spec.range = *axis.range;
  return spec;
}

}  // namespace

bool IsWellFormed(const FigureSpec& f) {
  for (const FigureLine& s : f.lines)
    if (!SameLength(s.x, s.y)) return false;
  for (const FigureMarkers& s : f.markers)
    if (!SameLength(s.x, s.y)) return false;
  for (const FigureBars& s : f.bars)
    if (!SameLength(s.x, s.y)) return false;
  for (const FigureBand& s : f.bands)
    if (!SameLength(s.x, s.lo) || !SameLength(s.x, s.hi)) return false;
  return true;
}

void DrawFigure(const FigureSpec& f, ImVec2 size) {
  HST_ASSERT(IsWellFormed(f) && "every series of a FigureSpec needs columns of equal length");
  plot::PlotSpec spec;
  spec.title = f.title.empty() ? nullptr : f.title.c_str();
  spec.x = AxisOf(f.x);
  spec.y = AxisOf(f.y);
  spec.legend = f.legend;
  spec.automation_name = f.automation_name.empty() ? nullptr : f.automation_name.c_str();
  const std::string id = "##figure:" + (f.automation_name.empty() ? f.title : f.automation_name);
  if (!plot::Begin(id.c_str(), size, spec)) return;
  for (const FigureBand& s : f.bands)
    plot::Band(s.label.c_str(), s.x.data(), s.lo.data(), s.hi.data(), Count(s.x),
               {.color = s.color, .role = s.role, .alpha = s.alpha});
  for (const FigureBars& s : f.bars)
    plot::Bars(s.label.c_str(), s.x.data(), s.y.data(), Count(s.x), s.width,
               {.color = s.color, .role = s.role, .baseline = s.baseline, .alpha = s.alpha});
  for (const FigureReferenceLine& s : f.references)
    plot::HLine(s.label.c_str(), s.y, {.color = s.color, .role = s.role, .thickness = s.thickness, .dashed = s.dashed});
  for (const FigureLine& s : f.lines)
    plot::Line(s.label.c_str(), s.x.data(), s.y.data(), Count(s.x),
               {.color = s.color, .role = s.role, .thickness = s.thickness});
  for (const FigureMarkers& s : f.markers)
    plot::Markers(s.label.c_str(), s.x.data(), s.y.data(), Count(s.x),
                  {.color = s.color, .role = s.role, .shape = s.shape, .size = s.size});
  plot::End();
}

}  // namespace hst::ui
