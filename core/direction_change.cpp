#include "core/direction_change.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.h"

namespace hst::core {

namespace {

constexpr double kSector = std::numbers::pi / 4.0;  // 45 degrees

// the positions the method looks at                                              (T x S)
Eigen::MatrixXd SpatialColumns(const Eigen::Ref<const Eigen::MatrixXd>& demo, const DirectionOptions& o) {
  std::vector<int> columns = o.spatial_columns;
  if (columns.empty())
    for (int c = 1; c < demo.cols(); ++c) columns.push_back(c);
  if (columns.empty()) throw InputError("the direction estimate needs at least one position column besides the input");
  Eigen::MatrixXd p(demo.rows(), static_cast<Eigen::Index>(columns.size()));
  for (std::size_t j = 0; j < columns.size(); ++j) {
    if (columns[j] < 0 || columns[j] >= demo.cols())
      throw InputError("position column " + std::to_string(columns[j] + 1) + " does not exist (the demonstration has " +
                       std::to_string(demo.cols()) + " columns)");
    p.col(static_cast<Eigen::Index>(j)) = demo.col(columns[j]);
  }
  return p;
}

// moving average over whole windows: row t is the mean of rows t .. t+W-1      (T-W+1 x S)
Eigen::MatrixXd Smooth(const Eigen::MatrixXd& p, int window) {
  const Eigen::Index n = p.rows() - window + 1;
  if (n <= 0) return Eigen::MatrixXd(0, p.cols());
  Eigen::MatrixXd out(n, p.cols());
  Eigen::RowVectorXd sum = p.topRows(window).colwise().sum();
  out.row(0) = sum / window;
  for (Eigen::Index t = 1; t < n; ++t) {
    sum += p.row(t + window - 1) - p.row(t - 1);
    out.row(t) = sum / window;
  }
  return out;
}

// two orthonormal axes of the plane the steps are measured in                       (S x 2)
Eigen::MatrixXd PlaneAxes(const Eigen::MatrixXd& smoothed, DirectionPlane plane) {
  const Eigen::Index s = smoothed.cols();
  Eigen::MatrixXd axes = Eigen::MatrixXd::Zero(s, 2);
  if (s == 1) {  // a single position channel: directions are its signs
    axes(0, 0) = 1.0;
    return axes;
  }
  int a = 0, b = 1;
  switch (plane) {
    case DirectionPlane::kPrincipal: {
      // the two directions of largest spread (eigenvalues come in increasing order)
      const Eigen::MatrixXd centred = smoothed.rowwise() - smoothed.colwise().mean();
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(centred.transpose() * centred);
      axes.col(0) = eig.eigenvectors().col(s - 1);
      axes.col(1) = eig.eigenvectors().col(s - 2);
      return axes;
    }
    case DirectionPlane::kXY: a = 0, b = 1; break;
    case DirectionPlane::kXZ: a = 0, b = 2; break;
    case DirectionPlane::kYZ: a = 1, b = 2; break;
  }
  if (b >= s) throw InputError("the chosen plane needs a third position column; use the principal plane or xy");
  axes(a, 0) = 1.0;
  axes(b, 1) = 1.0;
  return axes;
}

// whether sector s lies strictly between sectors a and b on the shorter way round the circle
// (either way when a and b are opposite)
bool SectorBetween(int s, int a, int b) {
  const int ab = ((b - a) % 8 + 8) % 8;
  const int as = ((s - a) % 8 + 8) % 8;
  if (ab == 0) return false;
  if (ab == 4) return as != 0 && as != 4;
  if (ab < 4) return as > 0 && as < ab;
  return as > ab;  // the way round through a - 1, a - 2, ...
}

void CheckOptions(const DirectionOptions& o) {
  if (o.smooth_window < 1) throw InputError("the smoothing window must be at least 1 sample");
  if (o.min_run < 1) throw InputError("the minimum run must be at least 1 step");
  if (!(o.min_step_fraction >= 0.0 && o.min_step_fraction < 1.0))
    throw InputError("the minimum step fraction must be in [0, 1)");
}

}  // namespace

DirectionSegmentation SegmentByDirection(const Eigen::Ref<const Eigen::MatrixXd>& demo, const DirectionOptions& o) {
  CheckOptions(o);
  DirectionSegmentation seg;
  const Eigen::MatrixXd smoothed = Smooth(SpatialColumns(demo, o), o.smooth_window);
  if (smoothed.rows() < 2) return seg;  // too short to have a direction: one segment

  // steps in the plane: lengths and angles
  const Eigen::MatrixXd uv = (smoothed.bottomRows(smoothed.rows() - 1) - smoothed.topRows(smoothed.rows() - 1)) *
                             PlaneAxes(smoothed, o.plane);
  const int steps = static_cast<int>(uv.rows());
  const Eigen::VectorXd length = uv.rowwise().norm();
  std::vector<double> sorted(length.data(), length.data() + steps);
  std::nth_element(sorted.begin(), sorted.begin() + steps / 2, sorted.end());
  const double median = sorted[steps / 2];
  // zero-length steps (repeated samples, pauses) carry no direction; a demonstration that
  // never moves is one segment
  const double min_length = std::max(o.min_step_fraction * median, 1e-12 * length.maxCoeff());
  if (!(length.maxCoeff() > 0.0)) {
    seg.labels.assign(steps, -1);
    return seg;
  }
  std::vector<double> angle(steps);
  for (int i = 0; i < steps; ++i) angle[i] = std::atan2(uv(i, 1), uv(i, 0));

  // the grid rotation: the length-weighted circular mean of 8 x angle puts the dominant
  // directions (taken modulo 45 degrees) on sector centres
  double grid = 0.0;
  if (o.align_sectors) {
    double c = 0.0, s = 0.0;
    for (int i = 0; i < steps; ++i) {
      if (length(i) <= min_length) continue;
      c += length(i) * std::cos(8.0 * angle[i]);
      s += length(i) * std::sin(8.0 * angle[i]);
    }
    grid = std::atan2(s, c) / 8.0;
  }
  seg.grid_rotation_rad = grid;

  // labels: sector k is centred on grid + k x 45 deg (aligned) or spans [k, k+1) x 45 deg (paper)
  const double offset = o.align_sectors ? grid - kSector / 2.0 : 0.0;
  seg.labels.assign(steps, -1);
  for (int i = 0; i < steps; ++i) {
    if (length(i) <= min_length) continue;
    double a = std::fmod(angle[i] - offset, 2.0 * std::numbers::pi);
    if (a < 0.0) a += 2.0 * std::numbers::pi;
    seg.labels[i] = std::min(7, static_cast<int>(a / kSector));
  }

  // runs of equal labels over the steps that have one
  struct Run {
    int label, start, length;
  };
  std::vector<Run> runs;
  for (int i = 0; i < steps; ++i) {
    if (seg.labels[i] < 0) continue;
    if (!runs.empty() && runs.back().label == seg.labels[i])
      ++runs.back().length;
    else
      runs.push_back({seg.labels[i], i, 1});
  }
  // short runs do not count; neighbours with the same label join
  std::vector<Run> kept;
  for (const Run& r : runs) {
    if (r.length < o.min_run) continue;
    if (!kept.empty() && kept.back().label == r.label)
      kept.back().length += r.length;
    else
      kept.push_back(r);
  }
  // the smoothing window rounds a sharp turn into up to W - 1 steps of in-between directions:
  // a run that short whose sector lies between its neighbours' is the turn, not a stroke
  for (bool dropped = true; dropped;) {
    dropped = false;
    for (std::size_t i = 1; i + 1 < kept.size(); ++i) {
      if (kept[i].length > o.smooth_window - 1) continue;
      if (!SectorBetween(kept[i].label, kept[i - 1].label, kept[i + 1].label)) continue;
      kept.erase(kept.begin() + static_cast<std::ptrdiff_t>(i));
      dropped = true;
      break;
    }
  }
  for (const Run& r : kept) seg.segment_starts.push_back(r.start);
  seg.segments = std::max<int>(1, static_cast<int>(kept.size()));
  return seg;
}

DirectionEstimate EstimateComponentsByDirection(const std::vector<Eigen::MatrixXd>& demos, const DirectionOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  CheckOptions(o);
  if (demos.empty()) throw InputError("the direction estimate needs at least one demonstration");
  DirectionEstimate est;
  for (std::size_t m = 0; m < demos.size(); ++m) {
    if (!demos[m].allFinite())
      throw InputError("demonstration " + std::to_string(m + 1) + " holds NaN or infinite values");
    est.per_demo.push_back(SegmentByDirection(demos[m], o).segments);
  }
  double sum = 0.0;
  for (const int c : est.per_demo) sum += c;
  est.mean = sum / static_cast<double>(est.per_demo.size());
  est.K = std::max(1, static_cast<int>(std::lround(est.mean)));
  est.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return est;
}

std::vector<Eigen::MatrixXd> DemoMatrices(const DemoSet& set) {
  std::vector<Eigen::MatrixXd> out;
  out.reserve(set.demos.size());
  for (const Demonstration& d : set.demos) {
    Eigen::MatrixXd m(d.samples(), 1 + set.channel_count());
    m.col(0) = d.input;
    m.rightCols(set.channel_count()) = d.values;
    out.push_back(std::move(m));
  }
  return out;
}

DirectionOptions DirectionOptionsFor(const DemoSet& set, DirectionOptions options) {
  if (!options.spatial_columns.empty()) return options;
  for (const char* name : {"x", "y", "z"}) {
    const int c = set.ChannelIndex(name);
    if (c >= 0) options.spatial_columns.push_back(1 + c);
  }
  if (options.spatial_columns.size() < 2) {
    options.spatial_columns.clear();
    for (int c = 0; c < set.channel_count(); ++c) options.spatial_columns.push_back(1 + c);
  }
  return options;
}

}  // namespace hst::core
