#include "core/spin_random.h"

#include <cmath>

namespace hst::core {

double SpinRandom::Normal() {
  // 1 - U keeps the logarithm's argument in (0, 1]
  const double u1 = 1.0 - Uniform();
  const double u2 = Uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

}  // namespace hst::core
