// The comparator itself: it must reject what a person would see as a change, forgive what the
// policy says it may, and say why in numbers. A comparator that cannot fail would make every
// screenshot test worthless.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/screens/golden.h"
#include "tests/screens/image_compare.h"

namespace hst::test {
namespace {

cv::Mat Golden(const char* name) {
  const cv::Mat g = cv::imread(GoldenPath(name), cv::IMREAD_COLOR);
  EXPECT_FALSE(g.empty()) << "missing golden " << GoldenPath(name);
  return g;
}

TEST(Comparator, AcceptsTheGoldenItself) {
  const cv::Mat g = Golden("gallery");
  ASSERT_FALSE(g.empty());
  const CompareResult r = CompareImages(g, g.clone(), {});
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.regions[0].bad, 0);
}

TEST(Comparator, RejectsAGoldenWithAnEightByEightBlockChanged) {
  const cv::Mat g = Golden("gallery");
  ASSERT_FALSE(g.empty());
  cv::Mat changed = g.clone();
  changed(cv::Rect(600, 300, 8, 8)) += cv::Scalar(60, 60, 60);
  // 64 px is only 0.006% of the frame, under the 0.05% budget: the solid-block rule catches it
  const CompareResult r = CompareImages(g, changed, {});
  EXPECT_FALSE(r.ok) << r.message;
  EXPECT_EQ(r.regions[0].bad, 64);
  EXPECT_TRUE(r.regions[0].has_block);
  EXPECT_EQ(r.regions[0].block_at, cv::Point(600, 300));
  EXPECT_NE(r.message.find("FAIL"), std::string::npos);
  EXPECT_FALSE(r.heat.empty());
  // the same 64 pixels scattered as thin noise (every other pixel of a line) pass
  cv::Mat noisy = g.clone();
  for (int i = 0; i < 64; ++i) noisy.at<cv::Vec3b>(100, 300 + 2 * i) += cv::Vec3b(60, 60, 60);
  const CompareResult n = CompareImages(g, noisy, {});
  EXPECT_TRUE(n.ok) << n.message;
  EXPECT_EQ(n.regions[0].bad, 64);
}

TEST(Comparator, RejectsAOnePixelLayoutShiftInTheChrome) {
  const cv::Mat g = Golden("gallery");
  ASSERT_FALSE(g.empty());
  cv::Mat shifted = g.clone();
  g(cv::Rect(0, 0, g.cols - 1, g.rows)).copyTo(shifted(cv::Rect(1, 0, g.cols - 1, g.rows)));
  const CompareResult strict = CompareImages(g, shifted, {});
  EXPECT_FALSE(strict.ok) << strict.message;
  // shift tolerance would hide it completely, which is why chrome never gets it
  ComparePolicy lenient;
  lenient.chrome = {16, 0.0005, 1};
  EXPECT_TRUE(CompareImages(g, shifted, lenient).ok);
}

TEST(Comparator, ShiftToleranceForgivesAOnePixelMoveOfThe3DViewOnly) {
  const cv::Mat g = Golden("gallery_scene");
  ASSERT_FALSE(g.empty());
  const cv::Rect view(200, 60, 1060, 690);
  cv::Mat moved = g.clone();
  g(view).copyTo(moved(view + cv::Point(0, 1)));
  ComparePolicy policy;
  policy.regions.push_back({"view", view + cv::Size(0, 1), {28, 0.005, 1}});
  const CompareResult r = CompareImages(g, moved, policy);
  EXPECT_TRUE(r.ok) << r.message;
  // but a changed colour in the view is still caught
  cv::Mat recoloured = g.clone();
  recoloured(cv::Rect(500, 300, 200, 200)) += cv::Scalar(0, 0, 80);
  EXPECT_FALSE(CompareImages(g, recoloured, policy).ok);
}

TEST(Comparator, MasksAreIgnoredAndSizeMismatchFails) {
  const cv::Mat g = Golden("gallery");
  ASSERT_FALSE(g.empty());
  cv::Mat changed = g.clone();
  changed(cv::Rect(1100, 780, 100, 20)) = cv::Scalar::all(255);
  ComparePolicy policy;
  EXPECT_FALSE(CompareImages(g, changed, policy).ok);
  policy.masks.push_back({"frame time", cv::Rect(1100, 780, 100, 20), {}});
  EXPECT_TRUE(CompareImages(g, changed, policy).ok);
  const CompareResult r = CompareImages(g, g(cv::Rect(0, 0, 640, 400)).clone(), {});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("size mismatch"), std::string::npos);
}

}  // namespace
}  // namespace hst::test
