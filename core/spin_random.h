// Seeded random numbers for the spinning experiment's variability (demonstrations, trials,
// sensor noise). std::mt19937_64 is fully specified by the standard and the conversions below are
// our own, so a seed gives the same numbers with every standard library.
#pragma once

#include <cstdint>
#include <random>

namespace hst::core {

class SpinRandom {
 public:
  explicit SpinRandom(std::uint64_t seed) : engine_(seed) {}

  // uniform in [0, 1)
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // standard normal (Box-Muller, one value per call)
  double Normal();
  double Normal(double mean, double sd) { return mean + sd * Normal(); }
  // a seed for an independent stream (one per demonstration or trial)
  std::uint64_t NextSeed() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace hst::core
