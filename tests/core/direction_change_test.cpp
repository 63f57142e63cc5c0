#include "core/direction_change.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "core/error.h"

namespace hst::core {
namespace {

// a demo matrix [t, x, y, z]: a polyline through the waypoints (rows), `per_leg` samples per
// leg, positional noise of standard deviation `noise`
Eigen::MatrixXd Polyline(const Eigen::MatrixXd& waypoints, int per_leg, double noise, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, noise);
  const int legs = static_cast<int>(waypoints.rows()) - 1;
  const int n = legs * per_leg + 1;
  Eigen::MatrixXd demo(n, 1 + waypoints.cols());
  for (int i = 0; i < n; ++i) {
    const int leg = std::min(i / per_leg, legs - 1);
    const double u = static_cast<double>(i - leg * per_leg) / per_leg;
    demo(i, 0) = 0.05 * i;
    for (int c = 0; c < waypoints.cols(); ++c)
      demo(i, 1 + c) = waypoints(leg, c) + u * (waypoints(leg + 1, c) - waypoints(leg, c)) + g(rng);
  }
  return demo;
}

Eigen::MatrixXd Points(std::initializer_list<std::initializer_list<double>> rows) {
  Eigen::MatrixXd m(rows.size(), rows.begin()->size());
  int i = 0;
  for (const auto& r : rows) {
    int j = 0;
    for (const double v : r) m(i, j++) = v;
    ++i;
  }
  return m;
}

int Segments(const Eigen::MatrixXd& demo, const DirectionOptions& o = {}) { return SegmentByDirection(demo, o).segments; }

TEST(DirectionChange, AStraightStrokeIsOneSegment) {
  EXPECT_EQ(Segments(Polyline(Points({{0, 0, 0}, {1, 0.3, 0}}), 40, 0.004, 1)), 1);
}

TEST(DirectionChange, AnLIsTwoSegments) {
  for (std::uint64_t seed = 0; seed < 10; ++seed)
    EXPECT_EQ(Segments(Polyline(Points({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}), 20, 0.004, seed)), 2) << "seed " << seed;
}

TEST(DirectionChange, ASquareIsFourSegments) {
  for (std::uint64_t seed = 0; seed < 10; ++seed)
    EXPECT_EQ(Segments(Polyline(Points({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 0}}), 12, 0.004, seed)), 4)
        << "seed " << seed;
}

TEST(DirectionChange, AZigZagCountsEveryLeg) {
  // five legs alternating at +-30 degrees, in a tilted plane of 3-D space
  const double c = std::cos(std::numbers::pi / 6), s = std::sin(std::numbers::pi / 6);
  Eigen::MatrixXd flat(6, 2);
  for (int i = 0; i < 6; ++i) flat.row(i) << i * c, (i % 2) * s;
  Eigen::MatrixXd tilt(2, 3);
  tilt << 1.0, 0.0, 0.0, 0.0, 0.6, 0.8;
  const Eigen::MatrixXd waypoints = flat * tilt;
  for (std::uint64_t seed = 0; seed < 10; ++seed) EXPECT_EQ(Segments(Polyline(waypoints, 10, 0.003, seed)), 5) << seed;
}

TEST(DirectionChange, PausesAndRepeatedSamplesDoNotSplitAStroke) {
  Eigen::MatrixXd demo = Polyline(Points({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}), 20, 0.0, 3);
  // hold still at the corner for 8 samples and repeat a sample in the middle of the first leg
  Eigen::MatrixXd held(demo.rows() + 9, demo.cols());
  held.topRows(21) = demo.topRows(21);
  for (int i = 0; i < 8; ++i) held.row(21 + i) = demo.row(20);
  held.row(29) = demo.row(20);
  held.bottomRows(demo.rows() - 21) = demo.bottomRows(demo.rows() - 21);
  held.col(0).setLinSpaced(0.0, 1.0);
  held.row(6) = held.row(5);
  const DirectionSegmentation seg = SegmentByDirection(held, DirectionOptions{});
  EXPECT_EQ(seg.segments, 2);
  EXPECT_EQ(std::count(seg.labels.begin(), seg.labels.end(), -1) > 0, true) << "the pause's steps are skipped";
}

TEST(DirectionChange, ThePlaneDecidesWhatIsSeen) {
  // an L in the x-z plane: the principal plane and xz see both strokes, xy only the first
  const Eigen::MatrixXd demo = Polyline(Points({{0, 0, 0}, {1, 0, 0}, {1, 0, 1}}), 20, 0.003, 4);
  DirectionOptions o;
  EXPECT_EQ(Segments(demo, o), 2);
  o.plane = DirectionPlane::kXZ;
  EXPECT_EQ(Segments(demo, o), 2);
  o.plane = DirectionPlane::kXY;
  EXPECT_EQ(Segments(demo, o), 1);
  o.plane = DirectionPlane::kYZ;
  EXPECT_EQ(Segments(demo, o), 1);
}

TEST(DirectionChange, TheLiteralReadingOverCountsNoisyData) {
  // strokes along the axes lie on the paper's sector boundaries: noise flips their labels
  const Eigen::MatrixXd demo = Polyline(Points({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}), 20, 0.004, 5);
  DirectionOptions literal;
  literal.align_sectors = false;
  literal.min_run = 1;
  literal.min_step_fraction = 0.0;
  literal.plane = DirectionPlane::kXY;
  EXPECT_GT(Segments(demo, literal), 4);
  DirectionOptions ours;
  ours.plane = DirectionPlane::kXY;
  EXPECT_EQ(Segments(demo, ours), 2);
}

TEST(DirectionChange, LabelsAreSectorsOfTheAlignedGrid) {
  // a noiseless L along +x then +y: two labels 90 degrees (two sectors) apart
  const DirectionSegmentation seg =
      SegmentByDirection(Polyline(Points({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}), 20, 0.0, 0), [] {
        DirectionOptions o;
        o.plane = DirectionPlane::kXY;
        return o;
      }());
  ASSERT_EQ(seg.labels.size(), 41u - 4u);
  EXPECT_NEAR(std::remainder(seg.grid_rotation_rad, std::numbers::pi / 4), 0.0, 1e-9);
  EXPECT_EQ(seg.labels.front(), 0);
  EXPECT_EQ(seg.labels.back(), 2);
  ASSERT_EQ(seg.segment_starts.size(), 2u);
  EXPECT_EQ(seg.segment_starts[0], 0);
  EXPECT_NEAR(seg.segment_starts[1], 18, 2);
}

TEST(DirectionChange, TheEstimateIsTheRoundedMeanOverDemonstrations) {
  const Eigen::MatrixXd l = Points({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}});
  const Eigen::MatrixXd u = Points({{0, 1, 0}, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}});
  std::vector<Eigen::MatrixXd> demos = {Polyline(l, 20, 0.003, 1), Polyline(l, 20, 0.003, 2), Polyline(u, 14, 0.003, 3)};
  DirectionEstimate e = EstimateComponentsByDirection(demos, DirectionOptions{});
  EXPECT_EQ(e.per_demo, (std::vector<int>{2, 2, 3}));
  EXPECT_NEAR(e.mean, 7.0 / 3.0, 1e-12);
  EXPECT_EQ(e.K, 2);
  demos.pop_back();
  demos.push_back(Polyline(u, 14, 0.003, 4));
  demos.push_back(Polyline(u, 14, 0.003, 5));
  demos.push_back(Polyline(u, 14, 0.003, 6));
  e = EstimateComponentsByDirection(demos, DirectionOptions{});
  EXPECT_NEAR(e.mean, 2.6, 1e-12);
  EXPECT_EQ(e.K, 3);
}

TEST(DirectionChange, ShortOrStillDemonstrationsAreOneSegment) {
  EXPECT_EQ(Segments(Eigen::MatrixXd::Zero(3, 4)), 1);
  EXPECT_EQ(Segments(Eigen::MatrixXd::Ones(30, 4)), 1);
}

TEST(DirectionChange, BadInputIsAClearError) {
  EXPECT_THROW(EstimateComponentsByDirection({}, DirectionOptions{}), InputError);
  Eigen::MatrixXd demo = Polyline(Points({{0, 0, 0}, {1, 0, 0}}), 10, 0.0, 0);
  demo(3, 2) = std::nan("");
  EXPECT_THROW(EstimateComponentsByDirection({demo}, DirectionOptions{}), InputError);
  demo(3, 2) = 0.0;
  DirectionOptions o;
  o.spatial_columns = {1, 7};
  EXPECT_THROW(SegmentByDirection(demo, o), InputError);
  o.spatial_columns = {1, 2};
  o.plane = DirectionPlane::kXZ;
  EXPECT_THROW(SegmentByDirection(demo, o), InputError);
  o = DirectionOptions{};
  o.smooth_window = 0;
  EXPECT_THROW(SegmentByDirection(demo, o), InputError);
  EXPECT_THROW(SegmentByDirection(Eigen::MatrixXd::Zero(10, 1), DirectionOptions{}), InputError);
}

TEST(DirectionChange, ADemoSetUsesItsPositionChannels) {
  DemoSet set;
  set.channels = {"force", "x", "y", "z"};
  Demonstration d;
  const Eigen::MatrixXd l = Polyline(Points({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}), 20, 0.0, 0);
  d.input = l.col(0);
  d.values.resize(l.rows(), 4);
  d.values.col(0).setLinSpaced(0.0, 5.0);  // a force ramp that is no movement
  d.values.rightCols(3) = l.rightCols(3);
  set.demos = {d};
  const DirectionOptions o = DirectionOptionsFor(set, DirectionOptions{});
  EXPECT_EQ(o.spatial_columns, (std::vector<int>{2, 3, 4}));
  const std::vector<Eigen::MatrixXd> demos = DemoMatrices(set);
  ASSERT_EQ(demos.size(), 1u);
  EXPECT_EQ(demos[0].cols(), 5);
  EXPECT_EQ(EstimateComponentsByDirection(demos, o).K, 2);
}

}  // namespace
}  // namespace hst::core
