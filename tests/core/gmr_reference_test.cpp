// ReferenceFromGmr: the guidance path and tube are the GMR conditional of the position columns.
#include "core/gmr_reference.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace hst::core {
namespace {

// one Gaussian over (t, x, y, z) where x, y, z depend linearly on t: GMR is the analytic
// conditional mean mu_O + S_OI / S_II (t - mu_t), covariance S_OO - S_OI S_IO / S_II
GaussianMixture LinearModel() {
  GaussianMixture m;
  m.weights = Eigen::VectorXd::Ones(1);
  m.means = Eigen::MatrixXd(1, 4);
  m.means << 1.0, 0.01, -0.02, 0.005;
  Eigen::MatrixXd c(4, 4);
  // positive-definite: the conditional x-y block is [[1.5e-5, 1e-5], [1e-5, 5e-5]]
  c << 0.25, 0.0025, -0.005, 0.0, 0.0025, 4e-5, -4e-5, 0.0, -0.005, -4e-5, 1.5e-4, 0.0, 0.0, 0.0, 0.0, 1e-6;
  m.covariances = {c};
  return m;
}

TEST(GmrReference, IsTheConditionalMeanWithItsCovarianceAsTheTube) {
  const GaussianMixture m = LinearModel();
  const ReferenceTrajectory r = ReferenceFromGmr(m, 0.5, 2.0);
  EXPECT_DOUBLE_EQ(r.start_s(), 0.0);
  EXPECT_NEAR(r.duration_s(), 1.5, 1e-12);
  EXPECT_EQ(r.samples(), 151);  // one per 10 ms
  ASSERT_TRUE(r.has_tube());
  const Eigen::Matrix3d s_oo = m.covariances[0].block(1, 1, 3, 3);
  const Eigen::Vector3d s_oi = m.covariances[0].block(1, 0, 3, 1);
  const Eigen::Matrix3d expected_cov = s_oo - s_oi * s_oi.transpose() / 0.25;
  for (double input : {0.5, 0.9, 1.37, 2.0}) {
    const Eigen::Vector3d expected =
        m.means.row(0).tail(3).transpose() + s_oi / 0.25 * (input - 1.0);
    const ReferencePoint p = r.At(input - 0.5);
    EXPECT_LT((p.p_m - expected).norm(), 1e-12) << input;
    if (input > 0.5 && input < 2.0) {
      EXPECT_LT((p.v_m_per_s - s_oi / 0.25).norm(), 1e-9) << input;
    }
    EXPECT_LT((p.covariance_m2 - expected_cov).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(GmrReference, MapsAStepIndexInputToSeconds) {
  const ReferenceTrajectory r = ReferenceFromGmr(LinearModel(), 0.0, 40.0, {0, {1, 2, 3}, 0.1, 0, {}});
  EXPECT_NEAR(r.duration_s(), 4.0, 1e-12);
}

TEST(GmrReference, RejectsUnusableRequests) {
  EXPECT_THROW(ReferenceFromGmr(LinearModel(), 1.0, 1.0), InputError);
  EXPECT_THROW(ReferenceFromGmr(LinearModel(), 0.0, 1.0, {0, {1, 2}, 1.0, 0, {}}), InputError);
  EXPECT_THROW(ReferenceFromGmr(LinearModel(), 0.0, 1.0, {0, {1, 2, 7}, 1.0, 0, {}}), InputError);
}

}  // namespace
}  // namespace hst::core
