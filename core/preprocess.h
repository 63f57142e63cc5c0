// Preprocessing of demonstrations before learning: uniform resampling in normalised time,
// moving-average smoothing and time normalisation.
//
// Order (as in the paper, whose recordings were already 40 samples long when smoothed):
//   1. resample each demo to T samples evenly spaced in its own normalised time s in [0, 1]
//      (s = (t - t_first) / (t_last - t_first)), channels linearly interpolated; the input
//      becomes t_first + s (t_last - t_first), so the demo's own time scale is kept
//   2. smooth every channel with a moving average of W samples (the input is not smoothed)
//   3. replace the input by the normalised time s (`unit`) or the step index 1..T (`step`,
//      the paper's "time step with length of 40 and step size is 1"), or keep it (`keep`)
// Each step is off by default; the paper's settings are T = 40, W = 4, time = step.
#pragma once

#include <string>

#include "core/demo_set.h"

namespace hst::core {

enum class TimeNormalisation {
  kKeep,  // the input as recorded (after resampling: evenly spaced over the demo's own span)
  kUnit,  // normalised time in [0, 1]
  kStep,  // the sample index 1..T
};

// clang-format off
struct PreprocessOptions {
  int resample = 0;                               // samples per demo after resampling; 0 = no resampling
  int smooth = 0;                                 // moving-average window in samples; 0 or 1 = no smoothing
  TimeNormalisation time = TimeNormalisation::kKeep;
};
// clang-format on

// "keep" | "unit" | "step"
const char* TimeNormalisationName(TimeNormalisation time);
// parse a name given by a user; throws InputError naming the allowed values
TimeNormalisation ParseTimeNormalisation(const std::string& name);

// T samples evenly spaced in the demo's normalised time, linear interpolation; T >= 2
Demonstration Resample(const Demonstration& demo, int T);

// moving average over W samples, per channel. The window of sample i is i - W/2 ... i + (W-1)/2
// (integer division: centred for odd W; for even W one more sample before than after, like
// MATLAB's movmean, which delays the signal by half a sample). At the ends the window is cut to
// the samples that exist, so the ends are averages of fewer samples instead of being pulled toward
// zero or dropped: the length stays T, a constant signal is kept everywhere and, for odd W, a
// linear one away from the ends. W >= 1.
Demonstration Smooth(const Demonstration& demo, int W);

// replace the input by normalised time or the step index (see TimeNormalisation)
Demonstration NormaliseTime(const Demonstration& demo, TimeNormalisation time);

// the three steps above, in that order, on one demo or a whole set; throws InputError when the
// options are out of range (T < 2, W < 0, or a window longer than a demo)
Demonstration Preprocess(const Demonstration& demo, const PreprocessOptions& options);
DemoSet Preprocess(const DemoSet& set, const PreprocessOptions& options);

}  // namespace hst::core
