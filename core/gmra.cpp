#include "core/gmra.h"

#include "core/error.h"

#include <string>

namespace hst::core {

GmrResult Gmra(const HiddenMarkovModel& hmm, const Eigen::Ref<const Eigen::MatrixXd>& inputs,
               const GmrOptions& options) {
  ValidateHmm(hmm);
  // the per-state conditionals; the forward variable replaces the priors, so any valid weights do
  GaussianMixture states = hmm.states;
  states.weights = Eigen::VectorXd::Constant(hmm.K(), 1.0 / hmm.K());
  GmrQuery query{GaussianMixtureRegression(states, options)};
  const int I = query.model().input_dim();
  const int O = query.model().output_dim();
  const int K = hmm.K();
  if (inputs.cols() != I)
    throw InputError("GMRa: the input sequence has " + std::to_string(inputs.cols()) +
                     " columns, the HMM's input split has " + std::to_string(I));
  if (!inputs.allFinite()) throw InputError("GMRa: the input sequence contains NaN or infinite values");
  const int T = static_cast<int>(inputs.rows());

  // forward variable on the input marginals
  Eigen::MatrixXd log_densities(K, T);
  Eigen::VectorXd x(I);
  for (int t = 0; t < T; ++t) {
    x = inputs.row(t).transpose();
    query.InputLogDensities(x, log_densities.col(t));
  }
  const HmmForward forward = ForwardFromLogDensities(hmm.transition, hmm.initial, log_densities.transpose());

  // each step's conditionals weighted by it
  GmrResult result;
  result.means.resize(T, O);
  result.covariances.assign(T, Eigen::MatrixXd(O, O));
  result.weights = forward.alpha;
  Eigen::VectorXd mean(O);
  Eigen::VectorXd h(K);
  for (int t = 0; t < T; ++t) {
    x = inputs.row(t).transpose();
    h = forward.alpha.row(t).transpose();
    query.QueryWithWeights(x, h, mean, result.covariances[t]);
    result.means.row(t) = mean.transpose();
  }
  return result;
}

}  // namespace hst::core
