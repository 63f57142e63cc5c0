// The real UI off-screen for screenshot tests: an OSMesa UiHost at a fixed size with the driver
// (and so the widget registry) installed, images as OpenCV BGR matrices.
#pragma once

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <memory>
#include <string>

#include "app/ui_host.h"
#include "app/ui_screens.h"
#include "tests/screens/golden.h"
#include "ui/ui_driver.h"

namespace hst::test {

inline cv::Mat ToBgr(const app::Image& image) {
  cv::Mat rgba(image.height, image.width, CV_8UC4, const_cast<std::uint8_t*>(image.rgba.data()));
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  return bgr;
}

// the integer pixel rectangle of an exposed item (its visible part)
inline cv::Rect RectOf(const ui::ExposedItem& item) {
  const int x0 = static_cast<int>(std::floor(item.clip_min.x)), y0 = static_cast<int>(std::floor(item.clip_min.y));
  const int x1 = static_cast<int>(std::ceil(item.clip_max.x)), y1 = static_cast<int>(std::ceil(item.clip_max.y));
  return cv::Rect(x0, y0, x1 - x0, y1 - y0);
}

// the machine-dependent readouts every screen shares
inline std::vector<Region> StandardMasks(const ui::Driver& driver) {
  return {{"status.frame_time", RectOf(driver.Item("status.frame_time")), {}}};
}

class ScreenHarness {
 public:
  ScreenHarness(const std::string& screen, int width = 1280, int height = 800) {
    app::HostOptions options;
    options.platform.width = width;
    options.platform.height = height;
    options.scale = 1.0f;
    const auto initial = app::InitialStateFor(screen);
    if (!initial) throw std::runtime_error("unknown screen " + screen);
    options.initial = *initial;
    std::string error;
    if (!host_.Open(options, &error)) throw std::runtime_error(error);
    host_.driver().Frames(3);  // warm-up: new windows are hidden in their first frame
  }

  app::UiHost& host() { return host_; }
  ui::Driver& driver() { return host_.driver(); }

  // settle with the pointer parked, then one captured frame
  cv::Mat Capture() {
    driver().Settle();
    return ToBgr(host_.DriverScreenshot());
  }

  // the integer pixel rectangle of an exposed item in the last frame
  cv::Rect Rect(const std::string& name) { return RectOf(driver().Item(name)); }

  RenderInfo Info() const {
    const ui::FontReport& f = host_.fonts();
    return {host_.GlRenderer(), host_.GlVersion(), f.fallback ? "built-in" : f.path, f.digest};
  }

  std::vector<Region> StandardMasks() { return test::StandardMasks(driver()); }

 private:
  app::UiHost host_;
};

}  // namespace hst::test
