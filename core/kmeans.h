// k-means clustering (k-means++ seeding from a fixed seed, Lloyd iterations) and the
// deterministic equal-time-bin partition: the two ways EM (core/em.h) starts without given
// parameters, and the building blocks of incremental k-means (core/model_selection.h).
//
// Data is N x D, one point per row. Every result depends only on the data and the seed: the
// random numbers come from std::mt19937_64, whose sequence the C++ standard fixes, turned into
// doubles by our own code (the standard distributions differ between library vendors).
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace hst::core {

// clang-format off
struct KMeansOptions {
  int clusters = 1;                  // K
  std::uint64_t seed = 0;            // seed of the k-means++ seeding
  int restarts = 1;                  // independent seedings (seed, seed+1, ...); lowest inertia wins
  int max_iter = 300;                // Lloyd iterations at most
  double tol = 1e-4;                 // stop when the centres' total squared shift is below
                                     // tol x the mean per-channel variance (scikit-learn's rule)
};

struct KMeansResult {
  Eigen::MatrixXd centres;           // one centre per row                                (K x D)
  Eigen::VectorXi labels;            // nearest centre of each point                       (N)
  Eigen::VectorXi counts;            // points per cluster                                 (K)
  double inertia = 0.0;              // sum of squared distances to the nearest centre
  int iterations = 0;                // Lloyd iterations of the winning restart
  bool converged = false;            // labels stopped changing or the shift fell below tol
  int empty_refilled = 0;            // times an empty cluster took over the farthest point
};
// clang-format on

// k-means++ seeding then Lloyd iterations; throws InputError when N < K or K < 1.
// An empty cluster takes over the point farthest from its centre (from a cluster of more than
// one point); with fewer distinct points than K some clusters stay empty (counts 0).
KMeansResult KMeans(const Eigen::Ref<const Eigen::MatrixXd>& data, const KMeansOptions& options);

// Lloyd iterations from the given centres (K x D); options.clusters and seed are ignored
KMeansResult KMeansFrom(const Eigen::Ref<const Eigen::MatrixXd>& data, const Eigen::MatrixXd& centres,
                        const KMeansOptions& options);

// greedy k-means++ seeding (Arthur & Vassilvitskii; 2 + ln K candidates per centre, the one that
// lowers the potential most is kept): K centres, deterministic for a seed              (K x D)
Eigen::MatrixXd KMeansPlusPlusCentres(const Eigen::Ref<const Eigen::MatrixXd>& data, int clusters,
                                      std::uint64_t seed);

// the given centres plus one chosen by the same greedy D^2 rule (incremental k-means)  (K+1 x D)
Eigen::MatrixXd AddKMeansPlusPlusCentre(const Eigen::Ref<const Eigen::MatrixXd>& data,
                                        const Eigen::MatrixXd& centres, std::uint64_t seed);

// equal-time-bin labels: column 0 (the input, e.g. time) split into K bins of equal width;
// when a bin would be empty (uneven sampling) the points are split into K groups of equal
// count in input order instead                                                         (N)
Eigen::VectorXi EqualTimeBinLabels(const Eigen::Ref<const Eigen::MatrixXd>& data, int clusters);

}  // namespace hst::core
