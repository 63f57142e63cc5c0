#include "core/preprocess.h"

#include <algorithm>

#include "core/error.h"

namespace hst::core {

const char* TimeNormalisationName(TimeNormalisation time) {
  switch (time) {
    case TimeNormalisation::kKeep: return "keep";
    case TimeNormalisation::kUnit: return "unit";
    case TimeNormalisation::kStep: return "step";
  }
  return "keep";
}

TimeNormalisation ParseTimeNormalisation(const std::string& name) {
  if (name == "keep") return TimeNormalisation::kKeep;
  if (name == "unit") return TimeNormalisation::kUnit;
  if (name == "step") return TimeNormalisation::kStep;
  throw InputError("unknown time normalisation '" + name + "' (use keep, unit or step)");
}

Demonstration Resample(const Demonstration& demo, int T) {
  HST_ASSERT(T >= 2 && "resampling needs at least two samples");
  HST_ASSERT(demo.samples() >= 2 && "a demo to resample needs at least two samples");
  const int n = demo.samples();
  const double t0 = demo.input(0);
  const double span = demo.input(n - 1) - t0;

  Demonstration out;
  out.input.resize(T);
  out.values.resize(T, demo.values.cols());
  // walk the source once: the query times only grow
  int j = 0;
  for (int i = 0; i < T; ++i) {
    const double s = static_cast<double>(i) / (T - 1);
    // exact end points, so the ends of the span survive rounding
    const double t = i == T - 1 ? demo.input(n - 1) : t0 + s * span;
    while (j < n - 2 && demo.input(j + 1) <= t) ++j;
    const double a = demo.input(j), b = demo.input(j + 1);
    const double w = std::clamp((t - a) / (b - a), 0.0, 1.0);
    out.input(i) = t;
    out.values.row(i) = (1.0 - w) * demo.values.row(j) + w * demo.values.row(j + 1);
  }
  return out;
}

Demonstration Smooth(const Demonstration& demo, int W) {
  HST_ASSERT(W >= 1 && "the smoothing window has at least one sample");
  const int n = demo.samples();
  Demonstration out = demo;
  if (W == 1) return out;
  const int before = W / 2, after = (W - 1) / 2;
  // prefix sums make every window O(1); rows of `prefix` are sums of the first r samples
  Eigen::MatrixXd prefix = Eigen::MatrixXd::Zero(n + 1, demo.values.cols());
  for (int i = 0; i < n; ++i) prefix.row(i + 1) = prefix.row(i) + demo.values.row(i);
  for (int i = 0; i < n; ++i) {
    const int lo = std::max(0, i - before), hi = std::min(n - 1, i + after);
    out.values.row(i) = (prefix.row(hi + 1) - prefix.row(lo)) / static_cast<double>(hi - lo + 1);
  }
  return out;
}

Demonstration NormaliseTime(const Demonstration& demo, TimeNormalisation time) {
  Demonstration out = demo;
  const int n = demo.samples();
  if (time == TimeNormalisation::kUnit) {
    const double t0 = demo.input(0), span = demo.input(n - 1) - demo.input(0);
    out.input = (demo.input.array() - t0) / span;
    out.input(n - 1) = 1.0;
  } else if (time == TimeNormalisation::kStep) {
    out.input = Eigen::VectorXd::LinSpaced(n, 1.0, static_cast<double>(n));
  }
  return out;
}

Demonstration Preprocess(const Demonstration& demo, const PreprocessOptions& options) {
  if (options.resample != 0 && options.resample < 2)
    throw InputError("resampling needs at least 2 samples per demo (got " + std::to_string(options.resample) + ")");
  if (options.smooth < 0) throw InputError("the smoothing window cannot be negative (got " + std::to_string(options.smooth) + ")");
  if (demo.samples() < 2) throw InputError("a demo needs at least 2 samples to be preprocessed");
  Demonstration out = options.resample > 0 ? Resample(demo, options.resample) : demo;
  if (options.smooth > out.samples())
    throw InputError("the smoothing window (" + std::to_string(options.smooth) + " samples) is longer than the demo (" +
                     std::to_string(out.samples()) + " samples)");
  if (options.smooth > 1) out = Smooth(out, options.smooth);
  return NormaliseTime(out, options.time);
}

DemoSet Preprocess(const DemoSet& set, const PreprocessOptions& options) {
  DemoSet out;
  out.input_name = set.input_name;
  out.channels = set.channels;
  out.demos.reserve(set.demos.size());
  for (int m = 0; m < set.demo_count(); ++m) {
    try {
      out.demos.push_back(Preprocess(set.demos[m], options));
    } catch (const InputError& e) {
      throw InputError("demo " + std::to_string(m + 1) + ": " + e.what());
    }
  }
  return out;
}

}  // namespace hst::core
