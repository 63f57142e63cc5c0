#include "core/gmr_reference.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/em.h"
#include "core/error.h"

namespace hst::core {

ReferenceTrajectory ReferenceFromGmr(const GaussianMixture& model, double input_from, double input_to,
                                     const GmrReferenceOptions& options) {
  if (!std::isfinite(input_from) || !std::isfinite(input_to) || !(input_to > input_from)) {
    throw InputError("guidance reference: the input range [" + std::to_string(input_from) + ", " +
                     std::to_string(input_to) + "] is empty or not finite");
  }
  if (!(options.seconds_per_input > 0) || !std::isfinite(options.seconds_per_input)) {
    throw InputError("guidance reference: seconds per input unit must be positive");
  }
  if (options.position_columns.size() != 3) {
    throw InputError("guidance reference: needs exactly three position columns (x, y, z), got " +
                     std::to_string(options.position_columns.size()));
  }
  // the whole model, not only the input blocks GMR factorises: a covariance that is not
  // positive-definite gives a "tube" that is not a covariance, and guidance would divide by it
  try {
    CheckMixture(model, model.D());
  } catch (const InputError& e) {
    throw InputError(std::string("guidance reference: the model is unusable: ") + e.what());
  }
  GmrOptions gmr_options;
  gmr_options.inputs = {options.input_column};
  gmr_options.outputs = options.position_columns;
  gmr_options.covariance = options.covariance;
  const GaussianMixtureRegression gmr(model, gmr_options);

  const double duration_s = (input_to - input_from) * options.seconds_per_input;
  const int steps = options.steps > 0 ? std::max(options.steps, 2)
                                      : std::max(50, static_cast<int>(std::ceil(duration_s / 0.01)) + 1);
  const Eigen::VectorXd inputs = Eigen::VectorXd::LinSpaced(steps, input_from, input_to);
  const GmrResult result = gmr.Reproduce(inputs);
  std::vector<Eigen::Matrix3d> tube(static_cast<std::size_t>(steps));
  for (int i = 0; i < steps; ++i) {
    const Eigen::Matrix3d c = result.covariances[static_cast<std::size_t>(i)];
    tube[static_cast<std::size_t>(i)] = 0.5 * (c + c.transpose());  // exactly symmetric
  }
  const Eigen::VectorXd t_s = (inputs.array() - input_from) * options.seconds_per_input;
  return ReferenceTrajectory::FromSamples(t_s, result.means, tube);
}

}  // namespace hst::core
