#include "core/gesture.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"

namespace hst::core {
namespace {

namespace fs = std::filesystem;

Gesture Corner() {
  Gesture g;
  g.name = "corner";
  g.start_m = Eigen::Vector3d(0.0, 0.0, 0.0);
  g.strokes = {{"right", Eigen::Vector3d(0.0, 0.03, 0.0), 1.0}, {"up", Eigen::Vector3d(0.0, 0.03, 0.03), 0.5}};
  g.dwell_s = 0.2;
  g.rest_before_s = 0.3;
  g.rest_after_s = 0.4;
  return g;
}

TEST(Gesture, NominalPerformanceIsMinimumJerkThroughTheWaypoints) {
  const GesturePath path = PlanPerformance(Corner(), HumanVariability::None(), 1);
  EXPECT_DOUBLE_EQ(path.duration_s, 0.3 + 1.0 + 0.2 + 0.5 + 0.4);
  ASSERT_EQ(path.strokes.size(), 2u);
  EXPECT_DOUBLE_EQ(path.strokes[0].start_s, 0.3);
  EXPECT_DOUBLE_EQ(path.strokes[1].start_s, 1.5);
  // rest, mid-stroke (min-jerk is at half way at half time), waypoint, dwell, end
  EXPECT_TRUE(path.PositionAt(0.1).isApprox(Eigen::Vector3d::Zero()));
  EXPECT_NEAR(path.PositionAt(0.8).y(), 0.015, 1e-15);
  // a known point on 10 s^3 - 15 s^4 + 6 s^5: s = 0.25 -> 0.103515625
  EXPECT_NEAR(path.PositionAt(0.55).y(), 0.03 * 0.103515625, 1e-15);
  EXPECT_NEAR((path.PositionAt(1.4) - Eigen::Vector3d(0, 0.03, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((path.PositionAt(10.0) - Eigen::Vector3d(0, 0.03, 0.03)).norm(), 0.0, 1e-15);
  // peak speed of a min-jerk stroke is 1.875 * distance / duration, at mid-stroke
  EXPECT_NEAR(path.VelocityAt(0.8).y(), 1.875 * 0.03 / 1.0, 1e-12);
  EXPECT_EQ(path.VelocityAt(1.4), Eigen::Vector3d::Zero());
}

TEST(Gesture, VelocityIsTheDerivativeOfPosition) {
  const GesturePath path = PlanPerformance(Corner(), HumanVariability(), 42);
  const double h = 1e-6;
  for (double t = 0.01; t < path.duration_s; t += 0.0371) {
    const Eigen::Vector3d numeric = (path.PositionAt(t + h) - path.PositionAt(t - h)) / (2 * h);
    EXPECT_LT((numeric - path.VelocityAt(t)).norm(), 1e-6) << t;
  }
}

TEST(Gesture, SameSeedSameDemosDifferentSeedDifferentDemos) {
  const Gesture g = Corner();
  const DemoSet a = PerformDemos(g, 3, 7, HumanVariability(), 100.0);
  const DemoSet b = PerformDemos(g, 5, 7, HumanVariability(), 100.0);
  for (int m = 0; m < 3; ++m) {
    EXPECT_EQ(a.demos[m].input, b.demos[m].input);  // demo m does not depend on the count
    EXPECT_EQ(a.demos[m].values, b.demos[m].values);
  }
  EXPECT_FALSE(a.demos[0].values.rows() == a.demos[1].values.rows() && a.demos[0].values == a.demos[1].values);
  const DemoSet c = PerformDemos(g, 1, 8, HumanVariability(), 100.0);
  EXPECT_FALSE(c.demos[0].values.rows() == a.demos[0].values.rows() && c.demos[0].values == a.demos[0].values);
  // DemoSeed ties the set to single performances
  const Performance p = Perform(g, HumanVariability(), DemoSeed(7, 2), 100.0);
  EXPECT_EQ(p.p_m, a.demos[2].values);
  EXPECT_EQ(a.channels, (std::vector<std::string>{"x", "y", "z"}));
  EXPECT_EQ(a.input_name, "t");
}

TEST(Gesture, SamplesAreUniformAndCoverTheDuration) {
  const GesturePath path = PlanPerformance(Corner(), HumanVariability(), 3);
  const Performance p = path.Sample(1000.0);
  ASSERT_GT(p.t_s.size(), 2);
  EXPECT_EQ(p.t_s(0), 0.0);
  EXPECT_LE(p.t_s(p.t_s.size() - 1), path.duration_s);
  EXPECT_GT(p.t_s(p.t_s.size() - 1), path.duration_s - 0.001);
  for (Eigen::Index k = 1; k < p.t_s.size(); ++k) EXPECT_NEAR(p.t_s(k) - p.t_s(k - 1), 0.001, 1e-12);
}

TEST(Gesture, HumanVariabilityIsVisibleButBounded) {
  const Gesture g = Corner();
  double max_end_error = 0.0, min_duration = 1e9, max_duration = 0.0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const GesturePath path = PlanPerformance(g, HumanVariability(), seed);
    max_end_error = std::max(max_end_error, (path.strokes.back().to_m - g.strokes.back().to_m).norm());
    min_duration = std::min(min_duration, path.duration_s);
    max_duration = std::max(max_duration, path.duration_s);
    // the tremor stays below its amplitude when the hand rests
    EXPECT_LT((path.PositionAt(0.0) - path.start_m).cwiseAbs().maxCoeff(), HumanVariability().tremor_m + 1e-12);
  }
  // offsets, scale and waypoint scatter move the end by millimetres, not centimetres
  EXPECT_GT(max_end_error, 0.002);
  EXPECT_LT(max_end_error, 0.02);
  // tempo and stroke timing change the duration by a few tenths of a second
  EXPECT_GT(max_duration - min_duration, 0.2);
  EXPECT_LT(max_duration - min_duration, 2.0);
}

TEST(Gesture, StaysInsideTheWorkspaceEvenForWildNovices) {
  Gesture g = Corner();
  g.start_m = Eigen::Vector3d(0.039, -0.039, 0.0);
  g.strokes = {{"far", Eigen::Vector3d(-0.039, 0.039, 0.039), 1.0}};
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    const Performance p = Perform(g, HumanVariability().Scaled(5.0), seed, 200.0);
    EXPECT_LE(p.p_m.cwiseAbs().maxCoeff(), kGestureWorkspaceHalfWidth_m);
    EXPECT_TRUE(p.p_m.allFinite());
  }
}

TEST(Gesture, JsonRoundTripAndBundledGesturesLoad) {
  const Gesture g = Corner();
  const Gesture back = ParseGesture(GestureToJson(g), "mem.json");
  EXPECT_EQ(back.name, g.name);
  ASSERT_EQ(back.strokes.size(), 2u);
  EXPECT_EQ(back.strokes[1].to_m, g.strokes[1].to_m);
  EXPECT_EQ(back.strokes[1].duration_s, g.strokes[1].duration_s);
  EXPECT_EQ(back.rest_after_s, g.rest_after_s);

  int count = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(HST_ASSETS_DIR) / "gestures")) {
    const Gesture loaded = LoadGesture(entry.path().string());
    EXPECT_GE(loaded.strokes.size(), 3u) << entry.path();
    EXPECT_EQ(loaded.name, entry.path().stem().string());
    EXPECT_GT(loaded.NominalDuration_s(), 3.0);
    ++count;
  }
  EXPECT_GE(count, 2);
}

struct BadGesture {
  const char* name;
  std::string json;
  const char* message;
};

class GestureBadInput : public ::testing::TestWithParam<BadGesture> {};

TEST_P(GestureBadInput, NamesTheJsonPath) {
  try {
    ParseGesture(GetParam().json, "g.json");
    FAIL() << GetParam().name;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().message), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("g.json", 0), 0u) << e.what();
  }
}

const std::string kStroke = R"({"to_m": [0.01, 0, 0], "duration_s": 1})";

INSTANTIATE_TEST_SUITE_P(
    EveryError, GestureBadInput,
    ::testing::Values(
        BadGesture{"syntax", "{\"name\": \"a\",\n \"start_m\": [0,0,0]\n \"strokes\": []}", "g.json:3:"},
        BadGesture{"no_name", R"({"start_m": [0,0,0], "strokes": [)" + kStroke + "]}", "missing key 'name'"},
        BadGesture{"outside", R"({"name": "a", "start_m": [0,0,0.05], "strokes": [)" + kStroke + "]}",
                   "start_m: outside the Falcon workspace"},
        BadGesture{"no_strokes", R"({"name": "a", "start_m": [0,0,0], "strokes": []})", "strokes: a gesture needs at least one stroke"},
        BadGesture{"two_coordinates", R"({"name": "a", "start_m": [0,0,0], "strokes": [{"to_m": [0,0], "duration_s": 1}]})",
                   "strokes[0].to_m: expected 3 numbers, found 2"},
        BadGesture{"zero_duration", R"({"name": "a", "start_m": [0,0,0], "strokes": [{"to_m": [0.01,0,0], "duration_s": 0}]})",
                   "strokes[0].duration_s: must be between"},
        BadGesture{"still", R"({"name": "a", "start_m": [0,0,0], "strokes": [{"to_m": [0,0,0], "duration_s": 1}]})",
                   "strokes[0].to_m: the stroke does not move"},
        BadGesture{"typo", R"({"name": "a", "start_m": [0,0,0], "strokes": [{"to_m": [0.01,0,0], "duraton_s": 1}]})",
                   "strokes[0]: unknown key 'duraton_s'"},
        BadGesture{"text_number", R"({"name": "a", "start_m": [0,"0",0], "strokes": [)" + kStroke + "]}",
                   "start_m[1]: expected a number, found a string"},
        BadGesture{"deep", std::string(100, '[') + std::string(100, ']'), "nested deeper than 64"}),
    [](const ::testing::TestParamInfo<BadGesture>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace hst::core
