#include "core/kmeans.h"

#include <gtest/gtest.h>

#include <random>
#include <set>

#include "core/error.h"

namespace hst::core {
namespace {

// three tight, well separated blobs of 40 points each in 2-D, in blob order
Eigen::MatrixXd ThreeBlobs(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 0.1);
  const double centres[3][2] = {{0.0, 0.0}, {5.0, 0.0}, {0.0, 5.0}};
  Eigen::MatrixXd x(120, 2);
  for (int i = 0; i < 120; ++i)
    for (int j = 0; j < 2; ++j) x(i, j) = centres[i / 40][j] + g(rng);
  return x;
}

TEST(KMeans, SameSeedSameResult) {
  const Eigen::MatrixXd x = ThreeBlobs(1);
  KMeansOptions o;
  o.clusters = 3;
  o.seed = 7;
  const KMeansResult a = KMeans(x, o);
  const KMeansResult b = KMeans(x, o);
  EXPECT_EQ(a.centres, b.centres);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(KMeansPlusPlusCentres(x, 3, 11), KMeansPlusPlusCentres(x, 3, 11));
}

TEST(KMeans, TheFirstSeedFollowsTheStandardEngine) {
  // the contract that makes seeds portable: std::mt19937_64 (whose sequence the standard fixes)
  // turned into [0, 1) by its top 53 bits, times N
  Eigen::MatrixXd line(1000, 1);
  for (int i = 0; i < 1000; ++i) line(i, 0) = i;
  for (const std::uint64_t seed : {0ull, 1ull, 20130709ull}) {
    std::mt19937_64 engine(seed);
    const int expected = static_cast<int>(static_cast<double>(engine() >> 11) * 0x1.0p-53 * 1000);
    EXPECT_EQ(KMeansPlusPlusCentres(line, 1, seed)(0, 0), expected) << "seed " << seed;
  }
}

TEST(KMeans, SeedsAreDataPointsAndCoverEveryBlob) {
  const Eigen::MatrixXd x = ThreeBlobs(2);
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const Eigen::MatrixXd c = KMeansPlusPlusCentres(x, 3, seed);
    std::set<int> blobs;
    for (int k = 0; k < 3; ++k) {
      int row = -1;
      for (int i = 0; i < x.rows(); ++i)
        if (x.row(i) == c.row(k)) row = i;
      ASSERT_GE(row, 0) << "a seed must be one of the points";
      blobs.insert(row / 40);
    }
    // greedy D^2 seeding practically never puts two seeds in one of these blobs
    EXPECT_EQ(blobs.size(), 3u) << "seed " << seed;
  }
}

TEST(KMeans, RecoversWellSeparatedClusters) {
  const Eigen::MatrixXd x = ThreeBlobs(3);
  KMeansOptions o;
  o.clusters = 3;
  const KMeansResult r = KMeans(x, o);
  EXPECT_TRUE(r.converged);
  // one label per blob, and every point of a blob shares it
  std::set<int> labels;
  for (int blob = 0; blob < 3; ++blob) {
    const int label = r.labels(blob * 40);
    labels.insert(label);
    for (int i = 0; i < 40; ++i) EXPECT_EQ(r.labels(blob * 40 + i), label);
    EXPECT_EQ(r.counts(label), 40);
    const Eigen::RowVectorXd mean = x.middleRows(blob * 40, 40).colwise().mean();
    EXPECT_NEAR((r.centres.row(label) - mean).norm(), 0.0, 1e-12) << "a centre is its cluster's mean";
  }
  EXPECT_EQ(labels.size(), 3u);
  // inertia is the sum of squared distances to the assigned centres
  double inertia = 0.0;
  for (int i = 0; i < x.rows(); ++i) inertia += (x.row(i) - r.centres.row(r.labels(i))).squaredNorm();
  EXPECT_NEAR(r.inertia, inertia, 1e-9);
}

TEST(KMeans, AnEmptyClusterTakesTheFarthestPoint) {
  const Eigen::MatrixXd x = ThreeBlobs(4);
  // the third centre is far from everything: it starts empty
  Eigen::MatrixXd start(3, 2);
  start << 0.0, 0.0, 2.5, 2.5, 100.0, 100.0;
  const KMeansResult r = KMeansFrom(x, start, KMeansOptions{});
  EXPECT_GE(r.empty_refilled, 1);
  EXPECT_TRUE((r.counts.array() > 0).all());
  EXPECT_EQ(r.counts.sum(), 120);
}

TEST(KMeans, FewerDistinctPointsThanClustersLeavesClustersEmptyWithoutFailing) {
  Eigen::MatrixXd x(6, 2);
  x << 1, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2;
  KMeansOptions o;
  o.clusters = 3;
  const KMeansResult r = KMeans(x, o);
  EXPECT_TRUE(r.centres.allFinite());
  EXPECT_EQ(r.counts.sum(), 6);
  EXPECT_EQ((r.counts.array() == 0).count(), 1);
  EXPECT_NEAR(r.inertia, 0.0, 1e-12);
}

TEST(KMeans, RejectsMoreClustersThanPoints) {
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(2, 3);
  KMeansOptions o;
  o.clusters = 3;
  EXPECT_THROW(KMeans(x, o), InputError);
  o.clusters = 0;
  EXPECT_THROW(KMeans(x, o), InputError);
}

TEST(KMeans, AddingACentreCoversTheUncoveredBlob) {
  const Eigen::MatrixXd x = ThreeBlobs(5);
  Eigen::MatrixXd two(2, 2);
  two << 0.0, 0.0, 5.0, 0.0;
  const Eigen::MatrixXd three = AddKMeansPlusPlusCentre(x, two, 3);
  ASSERT_EQ(three.rows(), 3);
  EXPECT_EQ(three.topRows(2), two);
  EXPECT_NEAR(three(2, 0), 0.0, 0.5);
  EXPECT_NEAR(three(2, 1), 5.0, 0.5);
}

TEST(EqualTimeBins, SplitsTheInputColumnIntoEqualBins) {
  Eigen::MatrixXd x(12, 2);
  for (int i = 0; i < 12; ++i) x.row(i) << i, 100.0 - i;
  const Eigen::VectorXi labels = EqualTimeBinLabels(x, 3);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(labels(i), i < 4 ? 0 : i < 8 ? 1 : 2) << i;
}

TEST(EqualTimeBins, FallsBackToEqualCountsWhenABinWouldBeEmpty) {
  // a gap in the input leaves the middle bin of three empty
  Eigen::MatrixXd x(6, 1);
  x << 0.0, 0.1, 0.2, 9.8, 9.9, 10.0;
  const Eigen::VectorXi labels = EqualTimeBinLabels(x, 3);
  EXPECT_EQ(labels, (Eigen::VectorXi(6) << 0, 0, 1, 1, 2, 2).finished());
}

}  // namespace
}  // namespace hst::core
