// The plot widget on its own, in a bare ImGui frame (no renderer): what it draws and exposes.
#include "ui/widget_plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

#include "ui/imgui_setup.h"
#include "ui/test_hooks.h"

namespace hst::ui {
namespace {

// one ImGui frame with a window holding whatever draw() submits; the registry sees it all
class PlotFrame {
 public:
  PlotFrame() {
    context_ = CreateUiContext({}, nullptr);
    ImGui::GetIO().DisplaySize = ImVec2(1000, 700);
    ImGui::GetIO().DeltaTime = 1.0f / 60.0f;
    InstallRegistry(&registry_);
  }
  ~PlotFrame() { DestroyUiContext(context_); }

  void Run(const std::function<void()>& draw, int frames = 2) {
    for (int i = 0; i < frames; ++i) {
      registry_.BeginFrame();
      ImGui::NewFrame();
      ImGui::SetNextWindowPos(ImVec2(0, 0));
      ImGui::SetNextWindowSize(ImVec2(1000, 700));
      ImGui::Begin("test", nullptr, ImGuiWindowFlags_NoDecoration);
      draw();
      ImGui::End();
      ImGui::Render();
      registry_.EndFrame();
    }
  }
  const WidgetRegistry& registry() const { return registry_; }

  // the largest vertex count of one draw list: must stay under 64k with 16-bit indices
  static int LargestDrawList() {
    int most = 0;
    const ImDrawData* d = ImGui::GetDrawData();
    for (int i = 0; i < d->CmdListsCount; ++i) most = std::max(most, d->CmdLists[i]->VtxBuffer.Size);
    return most;
  }

 private:
  ImGuiContext* context_ = nullptr;
  WidgetRegistry registry_;
};

TEST(PlotWidget, HugeSeriesAreDecimatedUnderTheVertexLimit) {
  PlotFrame f;
  // 30 s at 1 kHz, five times over: 150 000 points would be 600 000 vertices undecimated
  std::vector<double> t(30000), y(30000);
  for (int i = 0; i < 30000; ++i) {
    t[i] = i * 1e-3;
    y[i] = std::sin(t[i] * 7.0) + 0.1 * std::sin(t[i] * 900.0);
  }
  f.Run([&] {
    if (plot::Begin("##big", ImVec2(800, 400), {.automation_name = "big"})) {
      for (int k = 0; k < 5; ++k) plot::Line(("s" + std::to_string(k)).c_str(), t.data(), y.data(), 30000);
      plot::End();
    }
  });
  EXPECT_LT(PlotFrame::LargestDrawList(), 65536);
  for (int k = 0; k < 5; ++k) EXPECT_NE(f.registry().Find("big.series.s" + std::to_string(k)), nullptr) << k;
}

TEST(PlotWidget, AnUndecimatableSeriesIsSkippedInsteadOfAborting) {
  PlotFrame f;
  // a scatter-like x that goes back and forth cannot be decimated per column
  std::vector<double> x(40000), y(40000);
  for (int i = 0; i < 40000; ++i) {
    x[i] = std::sin(i * 0.37);
    y[i] = std::cos(i * 0.11);
  }
  const double ok_x[] = {0, 1}, ok_y[] = {0, 1};
  f.Run([&] {
    if (plot::Begin("##tangle", ImVec2(600, 400), {.automation_name = "tangle"})) {
      plot::Line("tangle", x.data(), y.data(), 40000);
      plot::Line("fine", ok_x, ok_y, 2);
      plot::End();
    }
  });
  EXPECT_LT(PlotFrame::LargestDrawList(), 65536);
  EXPECT_EQ(f.registry().Find("tangle.series.tangle"), nullptr);  // skipped, with a note on the plot
  EXPECT_NE(f.registry().Find("tangle.series.fine"), nullptr);
}

TEST(PlotWidget, EqualAspectDrawsACircleRound) {
  PlotFrame f;
  std::vector<double> x(64), y(64);
  for (int i = 0; i < 64; ++i) {
    x[i] = 3.0 * std::cos(2 * std::numbers::pi * i / 64);
    y[i] = 3.0 * std::sin(2 * std::numbers::pi * i / 64);
  }
  f.Run([&] {
    if (plot::Begin("##round", ImVec2(800, 300), {.equal_aspect = true, .automation_name = "round"})) {
      plot::Polygon("circle", x.data(), y.data(), 64);
      plot::End();
    }
  });
  const ExposedItem* c = f.registry().Find("round.series.circle");
  ASSERT_NE(c, nullptr);
  EXPECT_NEAR(c->max.x - c->min.x, c->max.y - c->min.y, 1.5f);
}

TEST(PlotWidget, NaNSamplesAreGapsNotGarbage) {
  PlotFrame f;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double x[] = {0, 1, 2, 3, 4}, y[] = {0, nan, 2, nan, 4};
  f.Run([&] {
    if (plot::Begin("##nan", ImVec2(400, 300), {.x = {.pad = 0.0}, .y = {.pad = 0.0}, .automation_name = "nan"})) {
      plot::Line("y", x, y, 5);
      plot::End();
    }
  });
  const ExposedItem* plot = f.registry().Find("nan");
  const ExposedItem* s = f.registry().Find("nan.series.y");
  ASSERT_NE(plot, nullptr);
  ASSERT_NE(s, nullptr);
  // the finite samples span the whole (unpadded) data area
  EXPECT_GT(s->max.x - s->min.x, 0.7f * (plot->max.x - plot->min.x));
  EXPECT_TRUE(std::isfinite(s->min.y) && std::isfinite(s->max.y));
}

TEST(PlotWidget, SameLabelSharesColourAndOneLegendEntry) {
  PlotFrame f;
  const double x[] = {0, 1}, a[] = {0, 1}, b[] = {1, 0};
  f.Run([&] {
    if (plot::Begin("##shared", ImVec2(400, 300), {.automation_name = "shared"})) {
      plot::Line("demo", x, a, 2, {.role = plot::Role::kTeacher});
      plot::Line("demo", x, b, 2);
      plot::Line("##hidden from the legend", x, b, 2);
      plot::End();
    }
  });
  EXPECT_NE(f.registry().Find("shared.legend.demo"), nullptr);
  EXPECT_EQ(f.registry().Find("shared.legend."), nullptr);
  // one series box covering both lines of "demo"
  const ExposedItem* demo = f.registry().Find("shared.series.demo");
  ASSERT_NE(demo, nullptr);
  EXPECT_GT(demo->max.y - demo->min.y, 100.0f);
}

TEST(PlotWidget, HoverMarksTheNearestSampleOfEverySeries) {
  PlotFrame f;
  const double x[] = {0, 1, 2, 3, 4}, a[] = {0, 1, 0, 1, 0}, b[] = {4, 3, 2, 1, 0};
  const auto draw = [&] {
    if (plot::Begin("##hover", ImVec2(500, 300), {.automation_name = "hover"})) {
      plot::Line("a", x, a, 5);
      plot::Markers("b", x, b, 5);
      plot::End();
    }
  };
  f.Run(draw);
  EXPECT_EQ(f.registry().Find("hover.hover.a"), nullptr);  // no pointer, no readout
  // the pointer a little right of x = 3: the readout marks the samples at x = 3
  ASSERT_NE(f.registry().Find("hover.series.a"), nullptr);
  const ExposedItem line = *f.registry().Find("hover.series.a");  // a copy: the next frame replaces it
  const float px_per_x = (line.max.x - line.min.x) / 4.0f;
  ImGui::GetIO().MousePos = ImVec2(line.min.x + 3.2f * px_per_x, 0.5f * (line.min.y + line.max.y));
  f.Run(draw);
  const ExposedItem* ha = f.registry().Find("hover.hover.a");
  const ExposedItem* hb = f.registry().Find("hover.hover.b");
  ASSERT_NE(ha, nullptr);
  ASSERT_NE(hb, nullptr);
  EXPECT_NEAR(0.5f * (ha->min.x + ha->max.x), line.min.x + 3 * px_per_x, 1.0f);
  EXPECT_NEAR(0.5f * (ha->min.y + ha->max.y), line.min.y, 1.0f);  // a(3) = 1, the top of series a
  EXPECT_NEAR(0.5f * (hb->min.x + hb->max.x), line.min.x + 3 * px_per_x, 1.0f);
}

TEST(PlotWidget, RolesFixTheColours) {
  EXPECT_EQ(plot::RoleColor(plot::Role::kTrainee), plot::palette::kVermillion);
  EXPECT_EQ(plot::RoleColor(plot::Role::kTeacher), plot::palette::kSkyBlue);
  // automatic colours never start with a role colour
  for (int i = 0; i < 3; ++i) {
    EXPECT_NE(plot::AutoColor(i), plot::RoleColor(plot::Role::kTrainee));
    EXPECT_NE(plot::AutoColor(i), plot::RoleColor(plot::Role::kTeacher));
  }
  EXPECT_EQ(plot::WithAlpha(IM_COL32(1, 2, 3, 255), 0.0f), IM_COL32(1, 2, 3, 0));
}

}  // namespace
}  // namespace hst::ui
