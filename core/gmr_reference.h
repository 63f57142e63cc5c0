// The guidance path from a skill model: the GMR mean of the position columns given time, with the
// GMR covariance as the tube, sampled finely enough for the servo loop's spline
// (core/reference_trajectory.h). Batch GMR (GaussianMixtureRegression::Reproduce) runs once
// here, off the servo thread; the loop then only interpolates.
#pragma once

#include <vector>

#include "core/gaussian_mixture.h"
#include "core/gmr.h"
#include "core/reference_trajectory.h"

namespace hst::core {

// clang-format off
struct GmrReferenceOptions {
  int input_column = 0;                      // the GMM column that is time (or a step index)
  std::vector<int> position_columns{1, 2, 3};  // the GMM columns of x, y, z (device frame, m)
  double seconds_per_input = 1.0;            // reference seconds per unit of the input column
  int steps = 0;                             // samples; 0 = one per 10 ms, at least 50
  GmrCovariance covariance = GmrCovariance::kTotal;
};
// clang-format on

// the reference over inputs [input_from, input_to], its time starting at 0:
// t = (input - input_from) * seconds_per_input. Throws InputError when the model or the columns
// are unusable (see GaussianMixtureRegression), or the range is empty or not finite.
ReferenceTrajectory ReferenceFromGmr(const GaussianMixture& model, double input_from, double input_to,
                                     const GmrReferenceOptions& options = {});

}  // namespace hst::core
