#include "ui/plot_math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace hst::ui::plot {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void ExpectTicks(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-12) << "tick " << i;
}

TEST(NiceNumber, RoundsToOneTwoFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(NiceNumber(0.25, true), 0.2);
  EXPECT_DOUBLE_EQ(NiceNumber(0.25, false), 0.5);
  EXPECT_DOUBLE_EQ(NiceNumber(7.3, true), 10.0);
  EXPECT_DOUBLE_EQ(NiceNumber(4.0, true), 5.0);
  EXPECT_DOUBLE_EQ(NiceNumber(1200, false), 2000.0);
  EXPECT_DOUBLE_EQ(NiceNumber(1.0, false), 1.0);
}

TEST(NiceTicks, UnitRangeInFiveSteps) {
  const Ticks t = NiceTicks({0, 1}, 5);
  ExpectTicks(t.major, {0, 0.2, 0.4, 0.6, 0.8, 1.0});
  EXPECT_DOUBLE_EQ(t.step, 0.2);
  // 0.2 steps are divided in 4: 0.05 apart, none on a major tick
  EXPECT_EQ(t.minor.size(), 15u);
  for (double m : t.minor) EXPECT_GT(std::abs(std::remainder(m, 0.2)), 1e-9);
}

TEST(NiceTicks, TicksStayInsideAnAwkwardRange) {
  const Ticks t = NiceTicks({-3.7, 12.1}, 6);
  EXPECT_DOUBLE_EQ(t.step, 5.0);
  ExpectTicks(t.major, {0, 5, 10});
  const Ticks n = NiceTicks({-0.0013, 0.0042}, 5);
  EXPECT_DOUBLE_EQ(n.step, 0.001);
  ExpectTicks(n.major, {-0.001, 0, 0.001, 0.002, 0.003, 0.004});
}

TEST(NiceTicks, ZeroIsExactlyZero) {
  // -0.3 + 3 * 0.1 is not 0 in floating point; the tick must be
  const Ticks t = NiceTicks({-0.3, 0.3}, 7);
  bool has_zero = false;
  for (double v : t.major)
    if (v == 0.0) has_zero = !std::signbit(v);
  EXPECT_TRUE(has_zero);
}

TEST(NiceTicks, IntegerTicksForCounts) {
  // K = 1..3 would get 0.5 steps; integer mode keeps whole numbers
  const Ticks t = NiceTicks({0.8, 3.2}, 6, true);
  EXPECT_DOUBLE_EQ(t.step, 1.0);
  ExpectTicks(t.major, {1, 2, 3});
  EXPECT_TRUE(t.minor.empty());
  const Ticks wide = NiceTicks({0, 100}, 5, true);
  EXPECT_DOUBLE_EQ(wide.step, 20.0);
}

TEST(NiceTicks, DegenerateRangeStillGetsTicks) {
  const Ticks t = NiceTicks({2.0, 2.0}, 5);
  EXPECT_GE(t.major.size(), 2u);
  for (double v : t.major) EXPECT_NEAR(v, 2.0, 0.5 + 1e-9);
}

TEST(FormatTick, DecimalsFollowTheStep) {
  EXPECT_EQ(FormatTick(0.4, 0.2), "0.4");
  EXPECT_EQ(FormatTick(3, 1), "3");
  EXPECT_EQ(FormatTick(0.05, 0.05), "0.05");
  EXPECT_EQ(FormatTick(1500, 500), "1500");
  EXPECT_EQ(FormatTick(-2.5, 0.5), "-2.5");
}

TEST(FormatTick, NeverMinusZero) {
  EXPECT_EQ(FormatTick(-1e-17, 0.1), "0.0");
  EXPECT_EQ(FormatTick(-0.0, 1), "0");
  EXPECT_EQ(FormatTick(-0.04, 1), "0");
}

TEST(FormatTick, ScientificForExtremeMagnitudes) {
  EXPECT_EQ(FormatTick(5e6, 1e6), "5e6");
  EXPECT_EQ(FormatTick(1.2e7, 1e6), "1.2e7");
  EXPECT_EQ(FormatTick(2e-5, 1e-5), "2e-5");
}

TEST(FitRange, IgnoresNaNAndPads) {
  const std::vector<double> a{1.0, kNaN, 3.0};
  const std::vector<double> b{std::numeric_limits<double>::infinity(), 2.0, -1.0};
  const Range r = FitRange({&a, &b}, 0.05);
  EXPECT_DOUBLE_EQ(r.lo, -1.0 - 0.2);
  EXPECT_DOUBLE_EQ(r.hi, 3.0 + 0.2);
}

TEST(FitRange, EmptyAndSingleValue) {
  const std::vector<double> none{kNaN};
  const Range e = FitRange({&none});
  EXPECT_DOUBLE_EQ(e.lo, 0.0);
  EXPECT_DOUBLE_EQ(e.hi, 1.0);
  const double one = 10.0;
  const Range s = FitValues(&one, 1, 0.0);
  EXPECT_DOUBLE_EQ(s.lo, 9.0);
  EXPECT_DOUBLE_EQ(s.hi, 11.0);
}

TEST(EqualAspect, OneUnitIsTheSameLengthOnBothAxes) {
  Range x{0, 10}, y{0, 1};
  EqualAspect(&x, &y, 400, 200);
  EXPECT_NEAR(x.span() / 400, y.span() / 200, 1e-12);
  EXPECT_DOUBLE_EQ(x.lo, 0.0);  // x already needed the most units per pixel: unchanged
  EXPECT_NEAR(0.5 * (y.lo + y.hi), 0.5, 1e-12);  // y grew around its centre
  Range x2{0, 1}, y2{0, 10};
  EqualAspect(&x2, &y2, 400, 200);
  EXPECT_NEAR(x2.span(), 20.0, 1e-12);
}

TEST(Transform, DataToPixelRoundTripsWithYUp) {
  const Transform t{{0, 10}, {-1, 1}, {100, 50, 500, 250}};
  EXPECT_FLOAT_EQ(DataToPixelX(t, 0), 100);
  EXPECT_FLOAT_EQ(DataToPixelX(t, 10), 500);
  EXPECT_FLOAT_EQ(DataToPixelY(t, 1), 50);   // top
  EXPECT_FLOAT_EQ(DataToPixelY(t, -1), 250); // bottom
  EXPECT_NEAR(PixelToDataX(t, DataToPixelX(t, 3.7)), 3.7, 1e-5);
  EXPECT_NEAR(PixelToDataY(t, DataToPixelY(t, -0.3)), -0.3, 1e-6);
}

TEST(DecimateMinMax, KeepsEveryColumnsExtremaAndStaysSmall) {
  const int n = 100000, columns = 200;
  std::vector<double> x(n), y(n);
  for (int i = 0; i < n; ++i) {
    x[i] = i * 1e-3;
    y[i] = std::sin(x[i]);
  }
  y[54321] = 50.0;   // a one-sample spike
  y[70001] = -50.0;
  const std::vector<int> kept = DecimateMinMax(x.data(), y.data(), n, {0, x.back()}, columns);
  EXPECT_LE(kept.size(), 4u * columns + 2);
  // indices ascending, so the polyline keeps its order
  for (size_t i = 1; i < kept.size(); ++i) EXPECT_LT(kept[i - 1], kept[i]);
  const auto has = [&](int i) { return std::find(kept.begin(), kept.end(), i) != kept.end(); };
  EXPECT_TRUE(has(54321));
  EXPECT_TRUE(has(70001));
  EXPECT_TRUE(has(0));
  EXPECT_TRUE(has(n - 1));
  // per column the decimated min and max equal the true ones
  const double col_w = x.back() / columns;
  for (int c = 0; c < columns; c += 17) {
    double tmin = 1e9, tmax = -1e9, dmin = 1e9, dmax = -1e9;
    for (int i = 0; i < n; ++i) {
      const int b = std::min(columns - 1, static_cast<int>(x[i] / col_w));
      if (b != c) continue;
      tmin = std::min(tmin, y[i]);
      tmax = std::max(tmax, y[i]);
    }
    for (int i : kept) {
      const int b = std::min(columns - 1, static_cast<int>(x[i] / col_w));
      if (b != c) continue;
      dmin = std::min(dmin, y[i]);
      dmax = std::max(dmax, y[i]);
    }
    EXPECT_EQ(dmin, tmin) << "column " << c;
    EXPECT_EQ(dmax, tmax) << "column " << c;
  }
}

TEST(DecimateMinMax, DropsNonFiniteAndKeepsNeighboursOutsideTheRange) {
  std::vector<double> x(1000), y(1000);
  for (int i = 0; i < 1000; ++i) {
    x[i] = i;
    y[i] = (i % 7 == 0) ? kNaN : i % 13;
  }
  const std::vector<int> kept = DecimateMinMax(x.data(), y.data(), 1000, {100.5, 899.5}, 10);
  ASSERT_FALSE(kept.empty());
  EXPECT_EQ(kept.front(), 100);  // the last finite sample left of the range
  EXPECT_EQ(kept.back(), 900);   // the first one right of it
  for (int i : kept) EXPECT_TRUE(std::isfinite(y[i]));
}

TEST(DecimateMinMax, ShortSeriesPassThrough) {
  const double x[] = {0, 1, 2}, y[] = {5, kNaN, 7};
  const std::vector<int> kept = DecimateMinMax(x, y, 3, {0, 2}, 100);
  EXPECT_EQ(kept, (std::vector<int>{0, 2}));
}

TEST(NearestIndex, BinarySearchPicksTheCloserNeighbour) {
  const double x[] = {0, 1, 2, 4};
  EXPECT_EQ(NearestIndex(x, 4, -5), 0);
  EXPECT_EQ(NearestIndex(x, 4, 1.4), 1);
  EXPECT_EQ(NearestIndex(x, 4, 1.6), 2);
  EXPECT_EQ(NearestIndex(x, 4, 3.1), 3);
  EXPECT_EQ(NearestIndex(x, 4, 99), 3);
  EXPECT_EQ(NearestIndex(x, 0, 1), -1);
}

}  // namespace
}  // namespace hst::ui::plot

namespace hst::ui::plot {
namespace {

TEST(DecimateBand, KeepsTheEnvelopePerColumn) {
  const int n = 20000, columns = 50;
  std::vector<double> x(n), lo(n), hi(n);
  for (int i = 0; i < n; ++i) {
    x[i] = i;
    lo[i] = -1.0 - (i % 10) * 0.1;  // the band's width wobbles quickly
    hi[i] = 1.0 + (i % 7) * 0.1;
  }
  const BandPoints b = DecimateBand(x.data(), lo.data(), hi.data(), n, {0, n - 1.0}, columns);
  ASSERT_EQ(b.x.size(), static_cast<size_t>(columns));
  for (size_t i = 0; i < b.x.size(); ++i) {
    EXPECT_NEAR(b.lo[i], -1.9, 1e-12);
    EXPECT_NEAR(b.hi[i], 1.6, 1e-12);
    if (i > 0) {
      EXPECT_GT(b.x[i], b.x[i - 1]);
    }
  }
}

TEST(DecimateBand, ShortBandsPassThroughWithoutNaN) {
  const double x[] = {0, 1, 2}, lo[] = {0, kNaN, 0}, hi[] = {1, 1, 1};
  const BandPoints b = DecimateBand(x, lo, hi, 3, {0, 2}, 10);
  EXPECT_EQ(b.x, (std::vector<double>{0, 2}));
}

}  // namespace
}  // namespace hst::ui::plot
