// The paper's estimate of the number of Gaussian components from changes of movement direction
// (Tonggoed & Charoenseang, AIM 2013, Sec. III.C, Figs. 3-5): smooth each demonstration, take
// the direction of every step between consecutive samples in a plane, classify it into one of 8
// sectors of 45 degrees, count the runs of equal labels (one straight stroke = one run = one
// Gaussian), and average the per-demonstration counts.
//
// Read literally this over-counts real, noisy data; the interpretation implemented here (see
// direction_change.cpp for the reasons) adds:
//   - smoothing by a moving average over `smooth_window` samples (the paper's W = 4), taken
//     over whole windows only (T - W + 1 smoothed samples), so the ends are not distorted;
//   - the plane: the demonstration's principal plane (PCA of its smoothed positions) by default,
//     or the plane of two of its position columns (xy, xz, yz);
//   - steps shorter than `min_step_fraction` of the demonstration's median step are zero-length
//     (pauses, repeated samples) and are skipped: their direction is noise;
//   - the sector grid is turned so that the dominant stroke directions fall on sector centres
//     rather than on boundaries, where sensor noise would flip labels (align_sectors);
//   - runs shorter than `min_run` steps do not count; the runs on either side of a dropped run
//     merge when they have the same label (a one-step flicker does not split a stroke);
//   - smoothing over W samples rounds a sharp turn into up to W - 1 steps of in-between
//     directions: a run no longer than that whose sector lies between the sectors of the runs
//     before and after it is the turn itself and does not count;
//   - a demonstration counts at least one segment; K = the rounded mean of the counts.
// The method is planar: a stroke perpendicular to the chosen plane is seen only through its
// projection.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/demo_set.h"

namespace hst::core {

enum class DirectionPlane {
  kPrincipal,  // each demonstration's principal plane (default)
  kXY,         // spatial columns 1 and 2
  kXZ,         // spatial columns 1 and 3
  kYZ,         // spatial columns 2 and 3
};

// clang-format off
struct DirectionOptions {
  int smooth_window = 4;             // moving-average window, samples (1: no smoothing)
  int min_run = 2;                   // shortest run of equal labels that counts, steps
  double min_step_fraction = 0.1;    // steps below this fraction of the median step are skipped
  DirectionPlane plane = DirectionPlane::kPrincipal;
  bool align_sectors = true;         // turn the sector grid onto the dominant directions;
                                     // false: the paper's grid, boundaries at multiples of 45 deg
  std::vector<int> spatial_columns;  // the position columns of a demo matrix (x, y, z, ...);
                                     // empty: every column but column 0 (the input)
};

// the segmentation of one demonstration
struct DirectionSegmentation {
  std::vector<int> labels;           // sector 0..7 of each smoothed step, -1 when skipped  (T - W)
  std::vector<int> segment_starts;   // step index at which each counted segment starts
  int segments = 1;                  // the demonstration's count, >= 1
  double grid_rotation_rad = 0.0;    // where sector 0 is centred, radians from the plane's first axis
};

struct DirectionEstimate {
  int K = 1;                         // rounded mean of per_demo, >= 1
  std::vector<int> per_demo;         // segments of each demonstration                     (M)
  double mean = 0.0;                 // mean of per_demo before rounding
  double seconds = 0.0;              // wall time
};
// clang-format on

// segment one demonstration given as rows of samples (T x C; the spatial columns as options say)
DirectionSegmentation SegmentByDirection(const Eigen::Ref<const Eigen::MatrixXd>& demo,
                                         const DirectionOptions& options);

// the estimate over demonstrations (each T_m x C); throws InputError for no demonstrations,
// non-finite values, bad column indices or option values
DirectionEstimate EstimateComponentsByDirection(const std::vector<Eigen::MatrixXd>& demos,
                                                const DirectionOptions& options);

// demo matrices [input, channels...] of a DemoSet, one per demonstration
std::vector<Eigen::MatrixXd> DemoMatrices(const DemoSet& set);

// options.spatial_columns for a DemoSet's demo matrices when none are given: the channels named
// x, y, z (those present, at least two), otherwise every channel
DirectionOptions DirectionOptionsFor(const DemoSet& set, DirectionOptions options);

}  // namespace hst::core
