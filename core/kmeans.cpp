#include "core/kmeans.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"

namespace hst::core {

namespace {

// uniform doubles in [0, 1) from the standard-fixed engine, identical on every platform
class SeededUniform {
 public:
  explicit SeededUniform(std::uint64_t seed) : engine_(seed) {}
  double Next() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  int Below(int n) { return std::min(n - 1, static_cast<int>(Next() * n)); }

 private:
  std::mt19937_64 engine_;
};

void CheckData(const Eigen::Ref<const Eigen::MatrixXd>& data, int clusters) {
  if (clusters < 1) throw InputError("k-means needs at least one cluster, got " + std::to_string(clusters));
  if (data.cols() < 1) throw InputError("k-means needs at least one channel");
  if (data.rows() < clusters)
    throw InputError("k-means: " + std::to_string(data.rows()) + " points cannot form " +
                     std::to_string(clusters) + " clusters");
  if (!data.allFinite()) throw InputError("k-means: the data holds NaN or infinite values");
}

// squared distance of every point to one centre                                     (N)
Eigen::VectorXd SquaredDistances(const Eigen::Ref<const Eigen::MatrixXd>& data, const Eigen::RowVectorXd& c) {
  Eigen::VectorXd d2 = Eigen::VectorXd::Zero(data.rows());
  for (Eigen::Index i = 0; i < data.cols(); ++i) d2.array() += (data.col(i).array() - c(i)).square();
  return d2;
}

// index into the cumulative weights for a uniform draw: sampling proportional to weight
int SampleIndex(const std::vector<double>& cumulative, double u) {
  const double target = u * cumulative.back();
  const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), target);
  return static_cast<int>(std::min<std::ptrdiff_t>(it - cumulative.begin(),
                                                   static_cast<std::ptrdiff_t>(cumulative.size()) - 1));
}

// one greedy k-means++ step: candidates drawn proportional to the squared distance to the
// nearest centre so far (closest2, updated), the one giving the lowest potential wins
Eigen::RowVectorXd NextCentre(const Eigen::Ref<const Eigen::MatrixXd>& data, Eigen::VectorXd& closest2, int trials,
                              SeededUniform& rng) {
  const int n = static_cast<int>(data.rows());
  std::vector<double> cumulative(n);
  std::partial_sum(closest2.data(), closest2.data() + n, cumulative.begin());
  if (!(cumulative.back() > 0.0)) {
    // every point sits on a centre already (duplicates): any point will do
    const int pick = rng.Below(n);
    return data.row(pick);
  }
  int best = -1;
  double best_potential = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_closest;
  for (int t = 0; t < trials; ++t) {
    const int candidate = SampleIndex(cumulative, rng.Next());
    const Eigen::VectorXd d2 = SquaredDistances(data, data.row(candidate)).cwiseMin(closest2);
    const double potential = d2.sum();
    if (potential < best_potential) {
      best_potential = potential;
      best = candidate;
      best_closest = d2;
    }
  }
  closest2 = best_closest;
  return data.row(best);
}

int GreedyTrials(int clusters) { return 2 + static_cast<int>(std::log(static_cast<double>(clusters))); }

// mean per-channel variance: the scale of scikit-learn's relative tolerance
double MeanVariance(const Eigen::Ref<const Eigen::MatrixXd>& data) {
  const Eigen::RowVectorXd mean = data.colwise().mean();
  return (data.rowwise() - mean).array().square().colwise().mean().mean();
}

}  // namespace

Eigen::MatrixXd KMeansPlusPlusCentres(const Eigen::Ref<const Eigen::MatrixXd>& data, int clusters,
                                      std::uint64_t seed) {
  CheckData(data, clusters);
  SeededUniform rng(seed);
  Eigen::MatrixXd centres(clusters, data.cols());
  centres.row(0) = data.row(rng.Below(static_cast<int>(data.rows())));
  Eigen::VectorXd closest2 = SquaredDistances(data, centres.row(0));
  const int trials = GreedyTrials(clusters);
  for (int k = 1; k < clusters; ++k) centres.row(k) = NextCentre(data, closest2, trials, rng);
  return centres;
}

Eigen::MatrixXd AddKMeansPlusPlusCentre(const Eigen::Ref<const Eigen::MatrixXd>& data, const Eigen::MatrixXd& centres,
                                        std::uint64_t seed) {
  const int k = static_cast<int>(centres.rows());
  CheckData(data, k + 1);
  HST_ASSERT(centres.cols() == data.cols() && "centres and data must have the same channels");
  SeededUniform rng(seed);
  Eigen::VectorXd closest2 = Eigen::VectorXd::Constant(data.rows(), std::numeric_limits<double>::infinity());
  for (int c = 0; c < k; ++c) closest2 = closest2.cwiseMin(SquaredDistances(data, centres.row(c)));
  Eigen::MatrixXd out(k + 1, data.cols());
  out.topRows(k) = centres;
  out.row(k) = NextCentre(data, closest2, GreedyTrials(k + 1), rng);
  return out;
}

KMeansResult KMeansFrom(const Eigen::Ref<const Eigen::MatrixXd>& data, const Eigen::MatrixXd& centres,
                        const KMeansOptions& options) {
  const int k = static_cast<int>(centres.rows());
  CheckData(data, k);
  HST_ASSERT(centres.cols() == data.cols() && "centres and data must have the same channels");
  const int n = static_cast<int>(data.rows());
  const double shift_tol = options.tol * MeanVariance(data);

  KMeansResult r;
  r.centres = centres;
  r.labels = Eigen::VectorXi::Constant(n, -1);
  Eigen::MatrixXd dist(n, k);
  Eigen::VectorXd nearest2(n);
  for (int iter = 0;; ++iter) {
    // assign: nearest centre, ties to the lower index
    for (int c = 0; c < k; ++c) dist.col(c) = SquaredDistances(data, r.centres.row(c));
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      int best = 0;
      dist.row(i).minCoeff(&best);
      nearest2(i) = dist(i, best);
      changed = changed || best != r.labels(i);
      r.labels(i) = best;
    }
    r.inertia = nearest2.sum();
    if (!changed || iter == options.max_iter) {
      r.iterations = iter;
      r.converged = !changed;
      break;
    }

    // update: cluster means; an empty cluster takes the farthest point of a cluster of >= 2
    r.counts = Eigen::VectorXi::Zero(k);
    for (int i = 0; i < n; ++i) ++r.counts(r.labels(i));
    for (int c = 0; c < k; ++c) {
      if (r.counts(c) > 0) continue;
      int far = -1;
      for (int i = 0; i < n; ++i)
        if (r.counts(r.labels(i)) > 1 && nearest2(i) > 0.0 && (far < 0 || nearest2(i) > nearest2(far))) far = i;
      if (far < 0) continue;  // fewer distinct points than clusters: it stays empty
      --r.counts(r.labels(far));
      r.labels(far) = c;
      r.counts(c) = 1;
      nearest2(far) = 0.0;
      ++r.empty_refilled;
    }
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(k, data.cols());
    for (int i = 0; i < n; ++i) sums.row(r.labels(i)) += data.row(i);
    Eigen::MatrixXd next = r.centres;
    for (int c = 0; c < k; ++c)
      if (r.counts(c) > 0) next.row(c) = sums.row(c) / r.counts(c);
    const double shift2 = (next - r.centres).squaredNorm();
    r.centres = next;
    if (shift2 <= shift_tol) {
      // scikit-learn's stop: centres barely moved; the labels follow the final centres
      for (int c = 0; c < k; ++c) dist.col(c) = SquaredDistances(data, r.centres.row(c));
      for (int i = 0; i < n; ++i) {
        int best = 0;
        dist.row(i).minCoeff(&best);
        nearest2(i) = dist(i, best);
        r.labels(i) = best;
      }
      r.inertia = nearest2.sum();
      r.iterations = iter + 1;
      r.converged = true;
      break;
    }
  }
  r.counts = Eigen::VectorXi::Zero(k);
  for (int i = 0; i < n; ++i) ++r.counts(r.labels(i));
  return r;
}

KMeansResult KMeans(const Eigen::Ref<const Eigen::MatrixXd>& data, const KMeansOptions& options) {
  CheckData(data, options.clusters);
  KMeansResult best;
  const int restarts = std::max(1, options.restarts);
  for (int r = 0; r < restarts; ++r) {
    const Eigen::MatrixXd seeds = KMeansPlusPlusCentres(data, options.clusters, options.seed + r);
    KMeansResult run = KMeansFrom(data, seeds, options);
    if (r == 0 || run.inertia < best.inertia) best = std::move(run);
  }
  return best;
}

Eigen::VectorXi EqualTimeBinLabels(const Eigen::Ref<const Eigen::MatrixXd>& data, int clusters) {
  CheckData(data, clusters);
  const int n = static_cast<int>(data.rows());
  const double lo = data.col(0).minCoeff();
  const double hi = data.col(0).maxCoeff();
  Eigen::VectorXi labels(n);
  Eigen::VectorXi counts = Eigen::VectorXi::Zero(clusters);
  if (hi > lo) {
    for (int i = 0; i < n; ++i) {
      const int bin = static_cast<int>((data(i, 0) - lo) / (hi - lo) * clusters);
      labels(i) = std::clamp(bin, 0, clusters - 1);
      ++counts(labels(i));
    }
  }
  if (hi > lo && (counts.array() > 0).all()) return labels;

  // equal counts in input order (stable, so equal inputs keep their row order)
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return data(a, 0) < data(b, 0); });
  for (int rank = 0; rank < n; ++rank)
    labels(order[rank]) = static_cast<int>(static_cast<long>(rank) * clusters / n);
  return labels;
}

}  // namespace hst::core
