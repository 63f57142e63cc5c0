#include "tests/screens/image_compare.h"

#include <opencv2/imgproc.hpp>

#include <cstdio>

namespace hst::test {

namespace {

// per pixel: the largest channel difference (CV_8U)
cv::Mat MaxChannelDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  std::vector<cv::Mat> ch;
  cv::split(d, ch);
  cv::Mat m = ch[0].clone();
  for (size_t i = 1; i < ch.size(); ++i) m = cv::max(m, ch[i]);
  return m;
}

// pixels where actual is outside [erode(golden) - t, dilate(golden) + t] in some channel
cv::Mat ShiftTolerantBad(const cv::Mat& golden, const cv::Mat& actual, int t, int shift) {
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * shift + 1, 2 * shift + 1));
  cv::Mat lo, hi;
  cv::erode(golden, lo, kernel);
  cv::dilate(golden, hi, kernel);
  cv::subtract(lo, cv::Scalar::all(t), lo);  // saturating
  cv::add(hi, cv::Scalar::all(t), hi);
  // inRange with array bounds works per pixel: 255 where every channel is inside
  cv::Mat inside;
  cv::inRange(actual, lo, hi, inside);
  cv::Mat bad = inside == 0;
  return bad;
}

}  // namespace

CompareResult CompareImages(const cv::Mat& golden, const cv::Mat& actual, const ComparePolicy& policy) {
  CompareResult result;
  if (golden.size() != actual.size() || golden.type() != actual.type()) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "size mismatch: golden %dx%d, actual %dx%d", golden.cols, golden.rows, actual.cols,
                  actual.rows);
    result.message = buf;
    return result;
  }
  const cv::Mat dmax = MaxChannelDiff(golden, actual);
  const cv::Rect all(0, 0, golden.cols, golden.rows);

  // which tolerance governs each pixel: 0 = chrome, i + 1 = region i, 255 = masked
  cv::Mat owner = cv::Mat::zeros(golden.size(), CV_8U);
  for (size_t i = 0; i < policy.regions.size(); ++i) owner(policy.regions[i].rect & all).setTo(static_cast<int>(i + 1));
  for (const Region& m : policy.masks) owner(m.rect & all).setTo(255);

  const auto evaluate = [&](const std::string& name, int id, const Tolerance& tol) {
    RegionResult r;
    r.name = name;
    const cv::Mat mine = owner == id;
    r.area = cv::countNonZero(mine);
    cv::Mat bad = tol.shift > 0 ? ShiftTolerantBad(golden, actual, tol.per_channel, tol.shift)
                                : cv::Mat(dmax > tol.per_channel);
    bad &= mine;
    r.bad = cv::countNonZero(bad);
    double max_diff = 0;
    cv::minMaxLoc(dmax, nullptr, &max_diff, nullptr, nullptr, mine);
    r.max_diff = static_cast<int>(max_diff);
    if (tol.block > 0 && r.bad > 0) {
      // a pixel survives the erosion only when its whole block x block neighbourhood changed
      cv::Mat solid;
      cv::erode(bad, solid, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(tol.block, tol.block)));
      std::vector<cv::Point> at;
      cv::findNonZero(solid, at);
      if (!at.empty()) {
        r.has_block = true;
        r.block_at = at.front() - cv::Point(tol.block / 2, tol.block / 2);
      }
    }
    r.ok = r.bad <= static_cast<long>(tol.max_frac * r.area) && !r.has_block;
    char line[320];
    std::snprintf(line, sizeof line,
                  "%s: t=%d shift=%d: %ld of %ld px over (%.4f%%, allowed %.4f%%), max diff %d%s%s\n", name.c_str(),
                  tol.per_channel, tol.shift, r.bad, r.area, 100.0 * r.frac(), 100.0 * tol.max_frac, r.max_diff,
                  r.has_block ? (", a solid " + std::to_string(tol.block) + "x" + std::to_string(tol.block) +
                                 " block of changes at (" + std::to_string(r.block_at.x) + ", " +
                                 std::to_string(r.block_at.y) + ")")
                                    .c_str()
                              : "",
                  r.ok ? "" : "  <-- FAIL");
    result.message += line;
    result.regions.push_back(r);
  };
  evaluate("chrome", 0, policy.chrome);
  for (size_t i = 0; i < policy.regions.size(); ++i)
    evaluate(policy.regions[i].name, static_cast<int>(i + 1), policy.regions[i].tolerance);

  result.ok = true;
  for (const RegionResult& r : result.regions) result.ok = result.ok && r.ok;
  // heat map: differences x8, masked pixels black
  cv::Mat scaled;
  dmax.convertTo(scaled, CV_8U, 8.0);
  scaled.setTo(0, owner == 255);
  cv::applyColorMap(scaled, result.heat, cv::COLORMAP_JET);
  return result;
}

}  // namespace hst::test
