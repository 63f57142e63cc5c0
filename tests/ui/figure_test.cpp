// DrawFigure in a bare ImGui frame (no renderer): every kind of series reaches the plot widget
// where its data says, with its legend entry.
#include "ui/figure.h"

#include <gtest/gtest.h>

#include <functional>

#include "ui/imgui_setup.h"
#include "ui/test_hooks.h"

namespace hst::ui {
namespace {

class FigureFrame {
 public:
  FigureFrame() {
    context_ = CreateUiContext({}, nullptr);
    ImGui::GetIO().DisplaySize = ImVec2(900, 700);
    ImGui::GetIO().DeltaTime = 1.0f / 60.0f;
    InstallRegistry(&registry_);
  }
  ~FigureFrame() { DestroyUiContext(context_); }

  void Run(const std::function<void()>& draw) {
    for (int i = 0; i < 2; ++i) {
      registry_.BeginFrame();
      ImGui::NewFrame();
      ImGui::SetNextWindowPos(ImVec2(0, 0));
      ImGui::SetNextWindowSize(ImVec2(900, 700));
      ImGui::Begin("test", nullptr, ImGuiWindowFlags_NoDecoration);
      draw();
      ImGui::End();
      ImGui::Render();
      registry_.EndFrame();
    }
  }
  const ExposedItem& Item(const std::string& name) const {
    const ExposedItem* item = registry_.Find(name);
    if (!item) throw std::runtime_error("not exposed: " + name);
    return *item;
  }
  bool Has(const std::string& name) const { return registry_.Find(name) != nullptr; }

 private:
  ImGuiContext* context_ = nullptr;
  WidgetRegistry registry_;
};

float MidY(const ExposedItem& i) { return 0.5f * (i.min.y + i.max.y); }

// every kind of series over a fixed 0..10 square
FigureSpec Everything() {
  FigureSpec f;
  f.title = "everything";
  f.x = {.label = "t (s)", .range = plot::Range{0, 10}};
  f.y = {.label = "y (m)", .range = plot::Range{0, 10}};
  f.bands.push_back({.label = "band", .x = {2, 8}, .lo = {1, 1}, .hi = {3, 3}});
  f.bars.push_back({.label = "bars", .x = {5}, .y = {4}, .width = 2, .baseline = 0});
  f.references.push_back({.label = "expected", .y = 5});
  f.lines.push_back({.label = "line", .x = {2, 8}, .y = {2, 8}});
  f.markers.push_back({.label = "##unlisted", .x = {8}, .y = {8}});
  f.automation_name = "fig";
  return f;
}

TEST(Figure, EverySeriesIsDrawnWhereItsDataSays) {
  FigureFrame frame;
  const FigureSpec f = Everything();
  frame.Run([&] { DrawFigure(f, ImVec2(600, 400)); });
  const ExposedItem& line = frame.Item("fig.series.line");
  const ExposedItem& ref = frame.Item("fig.series.expected");
  const ExposedItem& band = frame.Item("fig.series.band");
  const ExposedItem& bars = frame.Item("fig.series.bars");
  // y = 5 is half way up the line from 2 to 8, and the band spans the line's x
  EXPECT_NEAR(MidY(ref), MidY(line), 2.0f);
  EXPECT_NEAR(band.min.x, line.min.x, 2.0f);
  EXPECT_NEAR(band.max.x, line.max.x, 2.0f);
  // the band (1..3) lies below the line's middle, the bar (0..4) reaches from the bottom
  EXPECT_GT(band.min.y, MidY(line));
  EXPECT_GT(bars.max.y, band.max.y);
  // the reference line crosses the whole data area, wider than the line from 2 to 8
  EXPECT_LT(ref.min.x, line.min.x);
  EXPECT_GT(ref.max.x, line.max.x);
  // legend: every labelled series, not the "##" one
  for (const char* label : {"band", "bars", "expected", "line"})
    EXPECT_TRUE(frame.Has(std::string("fig.legend.") + label)) << label;
  EXPECT_FALSE(frame.Has("fig.legend.##unlisted"));
  EXPECT_FALSE(frame.Has("fig.legend."));
}

TEST(Figure, TwoFiguresInOneWindowKeepTheirOwnPlots) {
  FigureFrame frame;
  FigureSpec a = Everything(), b = Everything();
  b.automation_name = "other";
  b.lines[0].y = {8, 2};  // falling instead of rising
  frame.Run([&] {
    DrawFigure(a, ImVec2(400, 300));
    DrawFigure(b, ImVec2(400, 300));
  });
  EXPECT_LT(frame.Item("fig").max.y, frame.Item("other").min.y + 1.0f) << "the second plot is below the first";
  EXPECT_TRUE(frame.Has("other.series.line"));
}

TEST(Figure, IsWellFormedOnlyWithEqualColumns) {
  EXPECT_TRUE(IsWellFormed(Everything()));
  FigureSpec band = Everything();
  band.bands[0].hi.push_back(4);
  EXPECT_FALSE(IsWellFormed(band));
  FigureSpec markers = Everything();
  markers.markers[0].x.clear();
  EXPECT_FALSE(IsWellFormed(markers));
  FigureSpec bars = Everything();
  bars.bars[0].y.push_back(1);
  EXPECT_FALSE(IsWellFormed(bars));
}

}  // namespace
}  // namespace hst::ui
