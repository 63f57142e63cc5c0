// Dynamic time warping (thesis Sec. 2.2.4): the cheapest monotone alignment of two multi-channel
// sequences, and the alignment of a set of demonstrations to one reference on its time base.
//
// Cost of a pair of samples: the Euclidean distance ||a_i - b_j|| over all channels. Cumulative
// cost D(i, j) = ||a_i - b_j|| + min(D(i-1, j-1), D(i-1, j), D(i, j-1)) with D(0, 0) = ||a_0 - b_0||
// (the standard start, Calinon 2009 / Sakoe & Chiba 1978; the thesis' extracted text writes
// gamma(1, 1) = 0, which would drop the first pair's distance). Ties prefer the diagonal, then
// a step in a, then a step in b. Time O(N M) (O(N w) with a band), memory one byte per cell for
// the path (none for the cost alone).
#pragma once

#include "core/demo_set.h"

#include <Eigen/Core>
#include <vector>

namespace hst::core {

// clang-format off
struct DtwOptions {
  int band = -1;   // Sakoe-Chiba half-width in samples of b around the diagonal c_i = i (M-1)/(N-1):
                   // row i may use columns floor(c_i - band) .. ceil(c_i + band); < 0 = no band.
                   // Widened where needed so that a path from corner to corner exists
};

struct WarpPoint {
  int a;           // sample index in the first sequence
  int b;           // sample index in the second sequence
  bool operator==(const WarpPoint&) const = default;
};

struct DtwResult {
  double cost = 0.0;            // sum of the pair distances along the path
  std::vector<WarpPoint> path;  // from (0, 0) to (N-1, M-1); each step advances a, b or both by 1
};
// clang-format on

// the optimal warping of a (N x C) onto b (M x C), one sample per row; throws InputError when a
// sequence is empty or the channel counts differ
DtwResult Dtw(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b,
              const DtwOptions& options = {});
// the same cost without the path (no N x M storage)
double DtwCost(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b,
               const DtwOptions& options = {});

// clang-format off
struct AlignOptions {
  int reference = -1;                // demo index to align to; < 0 = the medoid
  std::vector<int> cost_channels;    // channels that define the cost; empty = all (all are resampled)
  DtwOptions dtw;
};

struct Alignment {
  DemoSet aligned;                   // every demo on the reference's input column        (M demos)
  int reference = 0;                 // the demo everything was aligned to
  std::vector<double> costs;         // DTW cost of each demo against the reference (0 for it) (M)
  std::vector<double> total_costs;   // each demo's summed cost to all others; empty unless the
                                     // medoid was searched                                    (M)
};
// clang-format on

// the demo with the least summed DTW cost to all others (ties: the lower index), and those sums
int MedoidDemo(const DemoSet& demos, const AlignOptions& options, std::vector<double>* total_costs = nullptr);

// warps every demo onto the reference's time base: aligned demo m gets the reference's input
// column, and at each reference sample the mean of demo m's samples the path maps to it.
// Throws InputError for an empty set, a bad reference index or channel list.
Alignment AlignDemos(const DemoSet& demos, const AlignOptions& options = {});

}  // namespace hst::core
