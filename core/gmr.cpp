#include "core/gmr.h"

#include "core/error.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace hst::core {

namespace {

// checks the column split and fills in the default outputs
GmrOptions CompleteSplit(GmrOptions options, int D) {
  if (options.inputs.empty()) throw InputError("GMR: no input column given");
  std::vector<bool> is_input(static_cast<size_t>(D), false);
  for (int c : options.inputs) {
    if (c < 0 || c >= D)
      throw InputError("GMR: input column " + std::to_string(c) + " is outside the model's " +
                       std::to_string(D) + " columns");
    if (is_input[c]) throw InputError("GMR: input column " + std::to_string(c) + " is given twice");
    is_input[c] = true;
  }
  if (options.outputs.empty()) {
    for (int c = 0; c < D; ++c)
      if (!is_input[c]) options.outputs.push_back(c);
    if (options.outputs.empty()) throw InputError("GMR: every model column is an input; nothing to predict");
    return options;
  }
  std::vector<bool> is_output(static_cast<size_t>(D), false);
  for (int c : options.outputs) {
    if (c < 0 || c >= D)
      throw InputError("GMR: output column " + std::to_string(c) + " is outside the model's " +
                       std::to_string(D) + " columns");
    if (is_input[c]) throw InputError("GMR: column " + std::to_string(c) + " is both input and output");
    if (is_output[c]) throw InputError("GMR: output column " + std::to_string(c) + " is given twice");
    is_output[c] = true;
  }
  return options;
}

// the sub-matrix of rows `rows` and columns `cols` of M
Eigen::MatrixXd Block(const Eigen::MatrixXd& M, const std::vector<int>& rows, const std::vector<int>& cols) {
  Eigen::MatrixXd out(rows.size(), cols.size());
  for (size_t r = 0; r < rows.size(); ++r)
    for (size_t c = 0; c < cols.size(); ++c) out(r, c) = M(rows[r], cols[c]);
  return out;
}


// the per-query combination, written as plain loops over the output dimension so that for the
// common small output sizes (a compile-time kO) they unroll completely; kO = 0 is any size.
// Components whose weight underflowed to exactly 0 are skipped: less work far from the data, and
// no 0 * inf there.
// clang-format off
struct CombineArgs {
  int K, I, O;
  const double* h;           // weights                                   (K)
  const double* diff;        // x - mu_k^I                                (I x K)
  const double* mean_out;    // mu_k^O                                    (O x K)
  const double* regression;  // A_k, column-major blocks                  (O x I*K)
  const double* cond_cov;    // S_k^c flattened                           (O*O x K)
  double* cond_means;        // m_k out                                   (O x K)
  double* mean;              // sum_k h_k m_k out                         (O)
  double* cov;               // covariance out, or nullptr for mean only  (O x O, leading dimension ld)
  Eigen::Index ld;
  bool total;                // law of total covariance, else sum h_k^2 S_k
};
// clang-format on

template <int kO>
void Combine(const CombineArgs& a) {
  const int O = kO > 0 ? kO : a.O;
  const int I = a.I;
  const Eigen::Index ld = a.ld;
  // the outputs never overlap each other or the inputs: say so, so they stay in registers
  double* __restrict mean = a.mean;
  double* __restrict cond_means = a.cond_means;
  double* __restrict cov = a.cov;
  for (int o = 0; o < O; ++o) mean[o] = 0.0;
  for (int k = 0; k < a.K; ++k) {
    const double h = a.h[k];
    if (h == 0.0) continue;
    double* __restrict m = cond_means + static_cast<Eigen::Index>(k) * O;
    const double* mu = a.mean_out + static_cast<Eigen::Index>(k) * O;
    const double* A = a.regression + static_cast<Eigen::Index>(k) * O * I;
    const double* d = a.diff + static_cast<Eigen::Index>(k) * I;
    for (int o = 0; o < O; ++o) m[o] = mu[o];
    for (int i = 0; i < I; ++i)
      for (int o = 0; o < O; ++o) m[o] += A[i * O + o] * d[i];
    for (int o = 0; o < O; ++o) mean[o] += h * m[o];
  }
  if (cov == nullptr) return;
  for (int c = 0; c < O; ++c)
    for (int r = 0; r < O; ++r) cov[c * ld + r] = 0.0;
  for (int k = 0; k < a.K; ++k) {
    const double h = a.h[k];
    if (h == 0.0) continue;
    const double* S = a.cond_cov + static_cast<Eigen::Index>(k) * O * O;
    const double w = a.total ? h : h * h;
    for (int c = 0; c < O; ++c)
      for (int r = 0; r < O; ++r) cov[c * ld + r] += w * S[c * O + r];
    if (!a.total) continue;
    // law of total covariance in its centred form sum_k h_k (S_k + (m_k - m)(m_k - m)^T): the
    // same value as sum_k h_k (S_k + m_k m_k^T) - m m^T without the cancellation of large means
    const double* m = cond_means + static_cast<Eigen::Index>(k) * O;
    for (int c = 0; c < O; ++c) {
      const double dc = h * (m[c] - mean[c]);
      for (int r = 0; r < O; ++r) cov[c * ld + r] += (m[r] - mean[r]) * dc;
    }
  }
}

void Combine(const CombineArgs& a) {
  switch (a.O) {
    case 1: return Combine<1>(a);
    case 2: return Combine<2>(a);
    case 3: return Combine<3>(a);
    case 4: return Combine<4>(a);
    case 8: return Combine<8>(a);
    default: return Combine<0>(a);
  }
}

}  // namespace

GaussianMixtureRegression::GaussianMixtureRegression(const GaussianMixture& gmm, GmrOptions options) {
  const int K = gmm.K();
  const int D = gmm.D();
  if (K < 1) throw InputError("GMR: the mixture has no component");
  HST_ASSERT(gmm.means.rows() == K && static_cast<int>(gmm.covariances.size()) == K &&
             "GaussianMixture: weights, means and covariances must have K entries each");
  options_ = CompleteSplit(std::move(options), D);
  const std::vector<int>& in = options_.inputs;
  const std::vector<int>& out = options_.outputs;
  const int I = input_dim();
  const int O = output_dim();

  // priors in the log domain; a zero weight is a component that never answers
  if (!(gmm.weights.array() >= 0.0).all() || !gmm.weights.allFinite() || gmm.weights.sum() <= 0.0)
    throw InputError("GMR: the mixture weights must be finite, non-negative and not all zero");
  log_prior_ = (gmm.weights / gmm.weights.sum()).array().log();

  log_norm_in_.resize(K);
  mean_in_.resize(I, K);
  mean_out_.resize(O, K);
  lower_in_.resize(I, I * K);
  inv_sd_in_.resize(K);
  regression_.resize(O, I * K);
  cond_cov_.resize(O * O, K);
  for (int k = 0; k < K; ++k) {
    const Eigen::MatrixXd& S = gmm.covariances[k];
    HST_ASSERT(S.rows() == D && S.cols() == D && "GaussianMixture: every covariance must be D x D");
    for (int i = 0; i < I; ++i) mean_in_(i, k) = gmm.means(k, in[i]);
    for (int o = 0; o < O; ++o) mean_out_(o, k) = gmm.means(k, out[o]);

    // input marginal: Cholesky factor and log-normaliser
    const Eigen::MatrixXd S_ii = Block(S, in, in);
    const Eigen::LLT<Eigen::MatrixXd> llt(S_ii);
    const Eigen::MatrixXd L = llt.matrixL();
    if (llt.info() != Eigen::Success || !(L.diagonal().array() > 0.0).all() || !L.allFinite())
      throw InputError("GMR: the input block of component " + std::to_string(k) +
                       "'s covariance is not positive-definite");
    lower_in_.middleCols(k * I, I) = L;
    if (I == 1) inv_sd_in_(k) = 1.0 / L(0, 0);
    log_norm_in_(k) = -0.5 * (I * std::log(2.0 * std::numbers::pi) + 2.0 * L.diagonal().array().log().sum());

    // regression matrix through solves: A_k^T = S_ii^-1 S_io
    const Eigen::MatrixXd S_io = Block(S, in, out);
    const Eigen::MatrixXd A = llt.solve(S_io).transpose();
    regression_.middleCols(k * I, I) = A;
    Eigen::MatrixXd cond = Block(S, out, out) - A * S_io;
    cond = 0.5 * (cond + cond.transpose());  // symmetric to the last bit
    cond_cov_.col(k) = Eigen::Map<const Eigen::VectorXd>(cond.data(), O * O);
  }
}

GmrResult GaussianMixtureRegression::Reproduce(const Eigen::Ref<const Eigen::MatrixXd>& inputs) const {
  if (inputs.cols() != input_dim())
    throw InputError("GMR: the query has " + std::to_string(inputs.cols()) + " input columns, the model expects " +
                     std::to_string(input_dim()));
  const int T = static_cast<int>(inputs.rows());
  GmrResult result;
  result.means.resize(T, output_dim());
  result.covariances.assign(T, Eigen::MatrixXd(output_dim(), output_dim()));
  result.weights.resize(T, K());
  GmrQuery query(*this);
  Eigen::VectorXd x(input_dim());
  Eigen::VectorXd mean(output_dim());
  for (int t = 0; t < T; ++t) {
    x = inputs.row(t).transpose();
    query.Query(x, mean, result.covariances[t]);
    result.means.row(t) = mean.transpose();
    result.weights.row(t) = query.weights().transpose();
  }
  return result;
}

GmrQuery::GmrQuery(GaussianMixtureRegression gmr)
    : gmr_(std::move(gmr)),
      diff_(gmr_.input_dim(), gmr_.K()),
      whitened_(gmr_.input_dim()),
      log_density_(gmr_.K()),
      weights_(gmr_.K()),
      cond_means_(gmr_.output_dim(), gmr_.K()) {}

void GmrQuery::Whiten(const Eigen::Ref<const Eigen::VectorXd>& input) {
  HST_ASSERT(input.size() == gmr_.input_dim() && "GMR query: input size must equal the number of input columns");
  const int I = gmr_.input_dim();
  const int K = gmr_.K();
  diff_ = (-gmr_.mean_in_).colwise() + input;
  if (I == 1) {
    // one input (time): the whitening is a scale, vectorised over the components
    log_density_ = gmr_.log_norm_in_.array() - 0.5 * (diff_.row(0).array() * gmr_.inv_sd_in_.array()).square().transpose();
    return;
  }
  for (int k = 0; k < K; ++k) {
    // forward substitution z = L_k^-1 (x - mu_k); I is small, so written out
    const double* L = gmr_.lower_in_.data() + static_cast<Eigen::Index>(k) * I * I;  // column-major I x I
    const double* d = diff_.col(k).data();
    double* z = whitened_.data();
    double quad = 0.0;
    for (int i = 0; i < I; ++i) {
      double v = d[i];
      for (int j = 0; j < i; ++j) v -= L[j * I + i] * z[j];
      z[i] = v / L[i * I + i];
      quad += z[i] * z[i];
    }
    log_density_[k] = gmr_.log_norm_in_[k] - 0.5 * quad;
  }
}

void GmrQuery::Responsibilities() {
  // log-sum-exp: the best component gets exp(0) = 1, so the sum is never 0
  const int K = gmr_.K();
  double best = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < K; ++k) {
    weights_[k] = gmr_.log_prior_[k] + log_density_[k];
    best = std::max(best, weights_[k]);
  }
  double sum = 0.0;
  for (int k = 0; k < K; ++k) {
    weights_[k] = std::exp(weights_[k] - best);
    sum += weights_[k];
  }
  const double inv = 1.0 / sum;
  for (int k = 0; k < K; ++k) weights_[k] *= inv;
}

void GmrQuery::Combine(Eigen::Ref<Eigen::VectorXd> mean, Eigen::Ref<Eigen::MatrixXd>* covariance) {
  HST_ASSERT(mean.size() == gmr_.output_dim() && "GMR query: mean must have one entry per output column");
  HST_ASSERT((covariance == nullptr ||
              (covariance->rows() == gmr_.output_dim() && covariance->cols() == gmr_.output_dim())) &&
             "GMR query: covariance must be O x O");
  CombineArgs args{gmr_.K(),
                   gmr_.input_dim(),
                   gmr_.output_dim(),
                   weights_.data(),
                   diff_.data(),
                   gmr_.mean_out_.data(),
                   gmr_.regression_.data(),
                   gmr_.cond_cov_.data(),
                   cond_means_.data(),
                   mean.data(),
                   covariance != nullptr ? covariance->data() : nullptr,
                   covariance != nullptr ? covariance->outerStride() : 0,
                   gmr_.options_.covariance == GmrCovariance::kTotal};
  hst::core::Combine(args);
}

void GmrQuery::Query(const Eigen::Ref<const Eigen::VectorXd>& input, Eigen::Ref<Eigen::VectorXd> mean,
                     Eigen::Ref<Eigen::MatrixXd> covariance) {
  Whiten(input);
  Responsibilities();
  Combine(mean, &covariance);
}

void GmrQuery::QueryMean(const Eigen::Ref<const Eigen::VectorXd>& input, Eigen::Ref<Eigen::VectorXd> mean) {
  Whiten(input);
  Responsibilities();
  Combine(mean, nullptr);
}

void GmrQuery::InputLogDensities(const Eigen::Ref<const Eigen::VectorXd>& input, Eigen::Ref<Eigen::VectorXd> out) {
  HST_ASSERT(out.size() == gmr_.K() && "GMR query: one log-density per component");
  Whiten(input);
  out = log_density_;
}

void GmrQuery::QueryWithWeights(const Eigen::Ref<const Eigen::VectorXd>& input,
                                const Eigen::Ref<const Eigen::VectorXd>& h, Eigen::Ref<Eigen::VectorXd> mean,
                                Eigen::Ref<Eigen::MatrixXd> covariance) {
  HST_ASSERT(h.size() == gmr_.K() && "GMR query: one weight per component");
  Whiten(input);
  weights_ = h;
  Combine(mean, &covariance);
}

}  // namespace hst::core
