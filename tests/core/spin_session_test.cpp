#include "core/spin_session.h"

#include <gtest/gtest.h>

namespace hst::core {
namespace {

TEST(SpinSession, SummarizesTheThesisTables) {
  SpinRow spin;
  spin.total_deg = {170, 183, 157, 160};
  Summarize(&spin);
  EXPECT_DOUBLE_EQ(spin.median_deg, 165.0);
  EXPECT_DOUBLE_EQ(spin.max_deg, 183.0);
  EXPECT_DOUBLE_EQ(spin.min_deg, 157.0);

  TargetRow row;
  row.target_deg = 90;
  for (double final_deg : {91.0, 88.0, 92.0}) {
    TrialOutcome o;
    o.final_deg = final_deg;
    o.error_deg = final_deg - 90;
    o.completion_s = 2.0;
    row.trials.push_back(o);
  }
  Summarize(&row);
  EXPECT_NEAR(row.mean_final_deg, 271.0 / 3, 1e-12);
  EXPECT_NEAR(row.mean_error_deg, 5.0 / 3, 1e-12);  // mean of |error|
  EXPECT_NEAR(row.rms_error_deg, std::sqrt(9.0 / 3), 1e-12);
  EXPECT_DOUBLE_EQ(row.mean_time_s, 2.0);
}

}  // namespace
}  // namespace hst::core
