#include "core/preprocess.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace hst::core {
namespace {

Demonstration Make(std::vector<double> t, std::vector<double> x) {
  Demonstration d;
  d.input = Eigen::Map<Eigen::VectorXd>(t.data(), static_cast<Eigen::Index>(t.size()));
  d.values = Eigen::Map<Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
  return d;
}

TEST(Resample, InterpolatesLinearlyOnUnevenSamples) {
  // x = 2 t + 1 sampled unevenly: linear interpolation reproduces it exactly
  const Demonstration d = Make({1.0, 1.1, 1.7, 2.0, 3.0}, {3.0, 3.2, 4.4, 5.0, 7.0});
  const Demonstration r = Resample(d, 5);
  ASSERT_EQ(r.samples(), 5);
  for (int i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(r.input(i), 1.0 + 0.5 * i);
    EXPECT_NEAR(r.values(i, 0), 2.0 * r.input(i) + 1.0, 1e-12);
  }
  EXPECT_EQ(r.input(4), 3.0);  // the end is exact
}

TEST(Resample, KnownAnswerOnAPiecewiseSignal) {
  // t = 0, 1, 3; x = 0, 10, 0 -> at t = 0, 0.75, 1.5, 2.25, 3: 0, 7.5, 7.5, 3.75, 0
  const Demonstration r = Resample(Make({0.0, 1.0, 3.0}, {0.0, 10.0, 0.0}), 5);
  const double expected[] = {0.0, 7.5, 7.5, 3.75, 0.0};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(r.values(i, 0), expected[i], 1e-12) << i;
}

TEST(Smooth, EvenWindowIsTwoBeforeOneAfterAndShrinksAtTheEnds) {
  // W = 4: the window of i is i-2 .. i+1, cut to the samples that exist
  //   i=0: {0,0}/2  i=1: {0,0,0}/3  i=2: {0,0,0,12}/4  i=3: {0,0,12,0}/4  i=4: {0,12,0,0}/4  i=5: {12,0,0}/3
  const Demonstration d = Make({0, 1, 2, 3, 4, 5}, {0, 0, 0, 12, 0, 0});
  const Demonstration s = Smooth(d, 4);
  const double expected[] = {0.0, 0.0, 3.0, 3.0, 3.0, 4.0};
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(s.values(i, 0), expected[i]) << i;
  EXPECT_EQ(s.input, d.input);  // the input is not smoothed
}

TEST(Smooth, OddWindowKeepsALineAwayFromTheEndsAndAConstantEverywhere) {
  Demonstration d = Make({0, 1, 2, 3, 4, 5, 6}, {0, 1, 2, 3, 4, 5, 6});
  d.values.conservativeResize(Eigen::NoChange, 2);
  d.values.col(1).setConstant(-2.5);
  const Demonstration s = Smooth(d, 3);
  for (int i = 1; i < 6; ++i) EXPECT_DOUBLE_EQ(s.values(i, 0), i);
  EXPECT_DOUBLE_EQ(s.values(0, 0), 0.5);  // (0 + 1) / 2
  for (int i = 0; i < 7; ++i) EXPECT_DOUBLE_EQ(s.values(i, 1), -2.5);
  EXPECT_EQ(Smooth(d, 1).values, d.values);
}

TEST(NormaliseTime, UnitAndStep) {
  const Demonstration d = Make({2.0, 2.5, 4.0}, {1, 2, 3});
  const Demonstration u = NormaliseTime(d, TimeNormalisation::kUnit);
  EXPECT_DOUBLE_EQ(u.input(1), 0.25);
  EXPECT_EQ(u.input(2), 1.0);
  const Demonstration s = NormaliseTime(d, TimeNormalisation::kStep);
  EXPECT_EQ(s.input, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(NormaliseTime(d, TimeNormalisation::kKeep).input, d.input);
}

TEST(Preprocess, PaperSettingsGiveFortyStepsPerDemo) {
  DemoSet set;
  set.channels = {"x"};
  set.demos = {Make({0.0, 1.0, 4.78}, {0.0, 1.0, 0.0}), Make({0.0, 0.5, 1.0, 5.0}, {1, 1, 1, 1})};
  const DemoSet p = Preprocess(set, {.resample = 40, .smooth = 4, .time = TimeNormalisation::kStep});
  ASSERT_EQ(p.demo_count(), 2);
  for (const Demonstration& d : p.demos) {
    EXPECT_EQ(d.samples(), 40);
    EXPECT_EQ(d.input(0), 1.0);
    EXPECT_EQ(d.input(39), 40.0);
  }
  for (int i = 0; i < 40; ++i) EXPECT_DOUBLE_EQ(p.demos[1].values(i, 0), 1.0);
  EXPECT_EQ(std::string(TimeNormalisationName(ParseTimeNormalisation("step"))), "step");
}

TEST(Preprocess, BadSettingsAreInputErrors) {
  DemoSet set;
  set.channels = {"x"};
  set.demos = {Make({0, 1, 2}, {0, 1, 2})};
  EXPECT_THROW(Preprocess(set, PreprocessOptions{1, 0, TimeNormalisation::kKeep}), InputError);
  EXPECT_THROW(Preprocess(set, PreprocessOptions{0, -1, TimeNormalisation::kKeep}), InputError);
  try {
    Preprocess(set, PreprocessOptions{0, 5, TimeNormalisation::kKeep});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("demo 1: the smoothing window (5 samples) is longer"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseTimeNormalisation("seconds"), InputError);
}

}  // namespace
}  // namespace hst::core
