#include "core/demo_set.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace hst::core {
namespace {

TEST(DemoSet, StacksDemosAsRowsWithInputFirst) {
  DemoSet set;
  set.channels = {"x", "y"};
  Demonstration a;
  a.input = Eigen::Vector2d(0.0, 0.1);
  a.values = (Eigen::MatrixXd(2, 2) << 1, 2, 3, 4).finished();
  Demonstration b;
  b.input = Eigen::VectorXd::LinSpaced(3, 0.0, 0.2);
  b.values = Eigen::MatrixXd::Constant(3, 2, 7.0);
  set.demos = {a, b};

  EXPECT_EQ(set.total_samples(), 5);
  EXPECT_EQ(set.ChannelIndex("y"), 1);
  EXPECT_EQ(set.ChannelIndex("z"), -1);
  const Eigen::MatrixXd s = set.Stacked();
  ASSERT_EQ(s.rows(), 5);
  ASSERT_EQ(s.cols(), 3);
  EXPECT_DOUBLE_EQ(s(1, 0), 0.1);
  EXPECT_DOUBLE_EQ(s(1, 2), 4.0);
  EXPECT_DOUBLE_EQ(s(4, 1), 7.0);
  EXPECT_EQ(set.StackedNames(), (std::vector<std::string>{"t", "x", "y"}));
}

TEST(InputError, NamesFileLineAndColumn) {
  const InputError e("demo.csv", 12, 3, "not a number: 'abc'");
  EXPECT_STREQ(e.what(), "demo.csv:12:3: not a number: 'abc'");
  EXPECT_EQ(e.line(), 12);
  EXPECT_EQ(e.column(), 3);
}

}  // namespace
}  // namespace hst::core
