#include "core/spin_timeline.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace hst::core {

SpinTimeline EstimateSpinTimeline(const Eigen::VectorXd& t, const Eigen::MatrixXd& q, const Eigen::MatrixXd& f) {
  const Eigen::Index T = t.size();
  if (T < 10 || q.rows() != T || f.rows() != T || q.cols() != 4 || f.cols() != 4)
    throw InputError("spin phases: need matching time, 4 joint angles and 4 tip forces with at least 10 samples");
  const Eigen::VectorXd fn = 0.5 * (f.col(0) + f.col(2));
  const Eigen::VectorXd ft = 0.5 * (f.col(1) + f.col(3));
  // joint rate magnitude by central differences
  Eigen::VectorXd rate = Eigen::VectorXd::Zero(T);
  for (Eigen::Index i = 1; i + 1 < T; ++i)
    rate(i) = ((q.row(i + 1) - q.row(i - 1)) / (t(i + 1) - t(i - 1))).cwiseAbs().maxCoeff();
  const double fn_peak = fn.maxCoeff();
  Eigen::Index ft_peak_i = 0;
  const double ft_peak = ft.maxCoeff(&ft_peak_i);
  if (!(fn_peak > 1.0) || !(ft_peak > 0.5))
    throw InputError("spin phases: the forces show no squeeze or no clockwise spin push");

  // first index from `from` where pred holds, or `fallback`
  auto first = [&](Eigen::Index from, auto pred, Eigen::Index fallback) {
    for (Eigen::Index i = std::max<Eigen::Index>(from, 0); i < T; ++i)
      if (pred(i)) return i;
    return fallback;
  };
  SpinTimeline tl;
  const Eigen::Index squeeze_start = first(0, [&](Eigen::Index i) { return fn(i) > 0.1 * fn_peak; }, 0);
  const Eigen::Index squeeze_end = first(squeeze_start, [&](Eigen::Index i) { return fn(i) > 0.9 * fn_peak; }, squeeze_start);
  const Eigen::Index grasp_start = std::min(first(1, [&](Eigen::Index i) { return rate(i) > 0.05; }, squeeze_start), squeeze_start);
  // the spin: walk back from the clockwise peak to where the push began
  Eigen::Index spin_start = ft_peak_i;
  while (spin_start > squeeze_end && ft(spin_start - 1) > 0.1 * ft_peak) --spin_start;
  const Eigen::Index windup_start = first(squeeze_end, [&](Eigen::Index i) { return ft(i) < -0.2; }, squeeze_end);
  const Eigen::Index release_start = first(ft_peak_i, [&](Eigen::Index i) { return fn(i) < 0.5 * fn_peak; }, T - 1);
  const Eigen::Index return_start = first(release_start, [&](Eigen::Index i) { return fn(i) < 0.1 * fn_peak; }, release_start);
  // back at rest: the rate stays low for 30 ms
  Eigen::Index return_end = T - 1;
  for (Eigen::Index i = return_start + 1, quiet = 0; i < T; ++i) {
    quiet = rate(i) < 0.05 ? quiet + 1 : 0;
    if (quiet > 0 && t(i) - t(i - quiet + 1) >= 0.03) {
      return_end = i - quiet + 1;
      break;
    }
  }
  tl.grasp_start_s = t(grasp_start);
  tl.squeeze_start_s = t(squeeze_start);
  tl.squeeze_end_s = t(squeeze_end);
  tl.windup_start_s = t(std::min(windup_start, spin_start));
  tl.windup_end_s = t(spin_start);
  tl.spin_start_s = t(spin_start);
  tl.release_start_s = t(release_start);
  tl.return_start_s = t(return_start);
  tl.return_end_s = t(return_end);
  tl.end_s = t(T - 1);
  return tl;
}

}  // namespace hst::core
