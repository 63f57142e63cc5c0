#include "core/dtw.h"

#include "core/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace hst::core {
namespace {

Eigen::MatrixXd Column(std::initializer_list<double> v) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(v.size()), 1);
  int i = 0;
  for (double x : v) m(i++, 0) = x;
  return m;
}

// the textbook O(N M) recursion over a full matrix, with an optional window
// floor(i s - band) <= j <= ceil(i s + band), s = (M-1)/(N-1)
double ReferenceDtw(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, int band) {
  const int N = static_cast<int>(a.rows()), M = static_cast<int>(b.rows());
  const double inf = std::numeric_limits<double>::infinity();
  const double slope = N > 1 ? double(M - 1) / (N - 1) : 0.0;
  Eigen::MatrixXd D = Eigen::MatrixXd::Constant(N, M, inf);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < M; ++j) {
      if (band >= 0 && (j < std::floor(i * slope - band + 1e-9) || j > std::ceil(i * slope + band - 1e-9))) continue;
      const double c = (a.row(i) - b.row(j)).norm();
      if (i == 0 && j == 0) {
        D(i, j) = c;
        continue;
      }
      double best = inf;
      if (i > 0 && j > 0) best = std::min(best, D(i - 1, j - 1));
      if (i > 0) best = std::min(best, D(i - 1, j));
      if (j > 0) best = std::min(best, D(i, j - 1));
      D(i, j) = c + best;
    }
  return D(N - 1, M - 1);
}

// a path must run corner to corner in unit steps, and its pair costs must add up to the cost
void ExpectValidPath(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const DtwResult& r) {
  ASSERT_FALSE(r.path.empty());
  EXPECT_EQ(r.path.front(), (WarpPoint{0, 0}));
  EXPECT_EQ(r.path.back(), (WarpPoint{static_cast<int>(a.rows()) - 1, static_cast<int>(b.rows()) - 1}));
  double sum = (a.row(0) - b.row(0)).norm();
  for (size_t k = 1; k < r.path.size(); ++k) {
    const int da = r.path[k].a - r.path[k - 1].a, db = r.path[k].b - r.path[k - 1].b;
    ASSERT_TRUE((da == 1 && db == 1) || (da == 1 && db == 0) || (da == 0 && db == 1)) << "step " << k;
    sum += (a.row(r.path[k].a) - b.row(r.path[k].b)).norm();
  }
  EXPECT_NEAR(sum, r.cost, 1e-9 * (1.0 + r.cost));
}

TEST(Dtw, ARepeatedSampleCostsNothing) {
  const DtwResult r = Dtw(Column({0, 1, 2}), Column({0, 0, 1, 2}));
  EXPECT_DOUBLE_EQ(r.cost, 0.0);
  EXPECT_EQ(r.path, (std::vector<WarpPoint>{{0, 0}, {0, 1}, {1, 2}, {2, 3}}));
}

TEST(Dtw, HandWorkedExample) {
  // |a_i - b_j|        cumulative D            (worked by hand)
  //   1 2 2 0            1 3 5 5
  //   2 1 1 3            3 2 3 6
  //   0 1 1 1            3 3 3 4
  // D(2,3) = 1 + min(D(1,2) = 3, D(1,3) = 6, D(2,2) = 3): the tie goes to the diagonal
  const DtwResult r = Dtw(Column({0, 3, 1}), Column({1, 2, 2, 0}));
  EXPECT_DOUBLE_EQ(r.cost, 4.0);
  EXPECT_EQ(r.path, (std::vector<WarpPoint>{{0, 0}, {1, 1}, {1, 2}, {2, 3}}));
  EXPECT_DOUBLE_EQ(DtwCost(Column({0, 3, 1}), Column({1, 2, 2, 0})), 4.0);
}

TEST(Dtw, CostIsTheEuclideanDistanceOverChannels) {
  Eigen::MatrixXd a(1, 2), b(2, 2);
  a << 0, 0;
  b << 3, 4,  //
      0, 0;
  // (0,0)-(3,4) is 5 (not 25), then (0,0)-(0,0) is 0
  const DtwResult r = Dtw(a, b);
  EXPECT_DOUBLE_EQ(r.cost, 5.0);
  EXPECT_EQ(r.path, (std::vector<WarpPoint>{{0, 0}, {0, 1}}));
}

TEST(Dtw, MatchesTheTextbookRecursionOnRandomSequences) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  // sizes around the 4-row strips of the implementation, including single rows and columns
  int compared = 0;
  const int sizes[][2] = {{1, 1}, {1, 7}, {7, 1}, {2, 3}, {3, 2}, {4, 4}, {5, 4}, {4, 9},
                          {9, 5}, {13, 13}, {17, 40}, {40, 17}, {64, 63}};
  for (const auto& nm : sizes) {
    for (int channels : {1, 3}) {
      Eigen::MatrixXd a(nm[0], channels), b(nm[1], channels);
      for (Eigen::Index k = 0; k < a.size(); ++k) a.data()[k] = g(rng);
      for (Eigen::Index k = 0; k < b.size(); ++k) b.data()[k] = g(rng);
      for (int band : {-1, 0, 1, 3}) {
        SCOPED_TRACE(testing::Message() << nm[0] << "x" << nm[1] << " C=" << channels << " band=" << band);
        const DtwResult r = Dtw(a, b, {band});
        ExpectValidPath(a, b, r);
        EXPECT_DOUBLE_EQ(DtwCost(a, b, {band}), r.cost);
        const double expected = ReferenceDtw(a, b, band);
        // where the reference window is too narrow to connect, ours widens it (so costs less)
        if (std::isfinite(expected)) {
          EXPECT_NEAR(r.cost, expected, 1e-9 * (1.0 + expected));
          ++compared;
        } else {
          EXPECT_TRUE(std::isfinite(r.cost));
        }
      }
    }
  }
  EXPECT_GE(compared, 90);  // of 104: only steep narrow bands are widened
}

TEST(Dtw, TheBandKeepsThePathNearTheDiagonal) {
  // b is a delayed by 10 samples: unbanded DTW absorbs the delay at no cost, a band of 3 cannot
  const int T = 60;
  Eigen::MatrixXd a(T, 1), b(T, 1);
  for (int i = 0; i < T; ++i) {
    a(i, 0) = std::sin(0.2 * i);
    b(i, 0) = std::sin(0.2 * std::max(0, i - 10));
  }
  const DtwResult free_path = Dtw(a, b);
  const DtwResult banded = Dtw(a, b, {3});
  ExpectValidPath(a, b, banded);
  int max_offset_free = 0;
  for (const WarpPoint& p : free_path.path) max_offset_free = std::max(max_offset_free, std::abs(p.a - p.b));
  for (const WarpPoint& p : banded.path) EXPECT_LE(std::abs(p.a - p.b), 3);
  EXPECT_GE(max_offset_free, 9);
  EXPECT_GT(banded.cost, free_path.cost + 1.0);
  EXPECT_NEAR(banded.cost, ReferenceDtw(a, b, 3), 1e-9);
  // band 0 on equal lengths is the plain sum of distances along the diagonal
  EXPECT_NEAR(Dtw(a, b, {0}).cost, (a - b).cwiseAbs().sum(), 1e-12);
  EXPECT_EQ(Dtw(a, b, {0}).path.size(), static_cast<size_t>(T));
}

TEST(Dtw, ANarrowBandOverASteepDiagonalStillConnects) {
  // 5 samples against 40: a band of 0 cannot hold a connected path, so it is widened
  Eigen::MatrixXd a = Eigen::VectorXd::LinSpaced(5, 0.0, 1.0);
  Eigen::MatrixXd b = Eigen::VectorXd::LinSpaced(40, 0.0, 1.0);
  const DtwResult r = Dtw(a, b, {0});
  ExpectValidPath(a, b, r);
}

TEST(Dtw, BadInputIsAnInputError) {
  EXPECT_THROW(Dtw(Eigen::MatrixXd(0, 1), Column({1})), InputError);
  EXPECT_THROW(Dtw(Eigen::MatrixXd::Zero(3, 2), Eigen::MatrixXd::Zero(3, 1)), InputError);
  EXPECT_THROW(Dtw(Column({0, std::nan(""), 1}), Column({1})), InputError);
  EXPECT_THROW(DtwCost(Column({0}), Column({std::numeric_limits<double>::infinity()})), InputError);
}

// a bump that is flat (zero) at both ends, sampled at integer steps
double Bump(double x) { return x < 20 || x > 60 ? 0.0 : std::pow(std::sin((x - 20) * 3.14159265358979 / 40), 2); }

Demonstration ShiftedBump(int shift, int T, double amplitude = 1.0) {
  Demonstration d;
  d.input = Eigen::VectorXd::LinSpaced(T, 0.0, (T - 1) * 0.01);
  d.values.resize(T, 2);
  for (int i = 0; i < T; ++i) {
    d.values(i, 0) = amplitude * Bump(i - shift);
    d.values(i, 1) = -2.0 * amplitude * Bump(i - shift);
  }
  return d;
}

TEST(AlignDemos, TimeShiftedCopiesRecoverTheReference) {
  DemoSet set;
  set.channels = {"x", "y"};
  set.demos = {ShiftedBump(0, 90), ShiftedBump(-6, 90), ShiftedBump(9, 100), ShiftedBump(3, 85)};
  AlignOptions options;
  options.reference = 0;
  const Alignment al = AlignDemos(set, options);
  EXPECT_EQ(al.reference, 0);
  ASSERT_EQ(al.aligned.demo_count(), 4);
  EXPECT_EQ(al.aligned.channels, set.channels);
  for (int m = 0; m < 4; ++m) {
    SCOPED_TRACE(m);
    EXPECT_NEAR(al.costs[m], 0.0, 1e-12);
    EXPECT_EQ(al.aligned.demos[m].input, set.demos[0].input);  // the reference's time base
    EXPECT_LT((al.aligned.demos[m].values - set.demos[0].values).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(AlignDemos, SamplesMappedToOneReferenceSampleAreAveraged) {
  DemoSet set;
  set.channels = {"x"};
  Demonstration ref, slow;
  ref.input = Eigen::Vector3d(0.0, 1.0, 2.0);
  ref.values = Column({0, 10, 20});
  slow.input = Eigen::VectorXd::LinSpaced(5, 0.0, 4.0);
  slow.values = Column({0, 9, 11, 12, 20});  // 9, 11 and 12 all map to the reference's 10
  set.demos = {ref, slow};
  AlignOptions options;
  options.reference = 0;
  const Alignment al = AlignDemos(set, options);
  EXPECT_DOUBLE_EQ(al.costs[1], 1.0 + 1.0 + 2.0);
  ASSERT_EQ(al.aligned.demos[1].samples(), 3);
  EXPECT_DOUBLE_EQ(al.aligned.demos[1].values(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(al.aligned.demos[1].values(1, 0), (9.0 + 11.0 + 12.0) / 3.0);
  EXPECT_DOUBLE_EQ(al.aligned.demos[1].values(2, 0), 20.0);
}

TEST(AlignDemos, TheDefaultReferenceIsTheMedoid) {
  DemoSet set;
  set.channels = {"x", "y"};
  // amplitudes 1.0, 1.3, 1.15: the third lies between the others
  set.demos = {ShiftedBump(0, 90, 1.0), ShiftedBump(4, 90, 1.3), ShiftedBump(-3, 95, 1.15)};
  const Alignment al = AlignDemos(set);
  EXPECT_EQ(al.reference, 2);
  ASSERT_EQ(al.total_costs.size(), 3u);
  // the totals are the pairwise DTW costs summed
  auto cost = [&](int p, int q) { return DtwCost(set.demos[p].values, set.demos[q].values); };
  EXPECT_NEAR(al.total_costs[0], cost(0, 1) + cost(0, 2), 1e-9);
  EXPECT_NEAR(al.total_costs[2], cost(0, 2) + cost(1, 2), 1e-9);
  EXPECT_EQ(MedoidDemo(set, {}), 2);
  EXPECT_DOUBLE_EQ(al.costs[2], 0.0);
  EXPECT_GT(al.costs[0], 0.0);
}

TEST(AlignDemos, CostChannelsChooseWhatDefinesTheWarp) {
  // channel 0 carries the timing, channel 1 is noise-free garbage that would mislead the warp
  DemoSet set;
  set.channels = {"x", "junk"};
  set.demos = {ShiftedBump(0, 90), ShiftedBump(7, 90)};
  for (int i = 0; i < 90; ++i) {
    set.demos[0].values(i, 1) = 0.0;
    set.demos[1].values(i, 1) = 5.0 * (i % 2);
  }
  AlignOptions options;
  options.reference = 0;
  options.cost_channels = {0};
  const Alignment al = AlignDemos(set, options);
  EXPECT_NEAR(al.costs[1], 0.0, 1e-12);
  EXPECT_LT((al.aligned.demos[1].values.col(0) - set.demos[0].values.col(0)).cwiseAbs().maxCoeff(), 1e-12);
  options.cost_channels = {2};
  EXPECT_THROW(AlignDemos(set, options), InputError);
  options.cost_channels = {};
  options.reference = 5;
  EXPECT_THROW(AlignDemos(set, options), InputError);
  EXPECT_THROW(AlignDemos(DemoSet{}), InputError);
}

}  // namespace
}  // namespace hst::core
