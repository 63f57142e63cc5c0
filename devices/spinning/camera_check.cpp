#include "devices/spinning/camera_check.h"

#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "devices/spinning/aruco_vision.h"
#include "devices/spinning/cv_image.h"

namespace hst::spin {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// the aruco back-end with a stopwatch around each frame
class TimedVision : public VisionBackend {
 public:
  explicit TimedVision(VisionBackend& inner) : inner_(inner) {}
  std::optional<double> MeasureAngle(SpinModel& model, core::SpinRandom& noise) override {
    const auto t0 = std::chrono::steady_clock::now();
    auto a = inner_.MeasureAngle(model, noise);
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++frames_;
    return a;
  }
  const char* name() const override { return inner_.name(); }
  double ms_per_frame() const { return frames_ ? 1000.0 * seconds_ / frames_ : 0.0; }

 private:
  VisionBackend& inner_;
  double seconds_ = 0.0;
  int frames_ = 0;
};

// a snapshot with the detected tag outlined and the true state written on it
cv::Mat Annotated(const Image& frame, double t, double angle_deg, double speed_deg_s, const char* phase) {
  cv::Mat m = ToMat(frame);
  if (const auto det = DetectMarker(frame)) {
    for (int k = 0; k < 4; ++k) {
      const auto& a = det->corners_px[k];
      const auto& b = det->corners_px[(k + 1) % 4];
      cv::line(m, cv::Point2f(a[0], a[1]), cv::Point2f(b[0], b[1]), k == 0 ? cv::Scalar(0, 0, 255) : cv::Scalar(0, 200, 0), 2, cv::LINE_AA);
    }
  }
  char text[160];
  std::snprintf(text, sizeof(text), "t=%.3f s  phi=%.1f deg  omega=%.0f deg/s  %s", t, angle_deg, speed_deg_s, phase);
  cv::putText(m, text, cv::Point(10, 24), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  cv::Mat small;
  cv::resize(m, small, cv::Size(m.cols / 2, m.rows / 2), 0, 0, cv::INTER_AREA);
  return small;
}

}  // namespace

CameraCheck RunCameraCheck(SpinModel& model, const core::SpinParams& params, const SpinMotion& motion,
                           double target_deg, double delay_s, std::uint64_t seed) {
  CameraCheck check;
  ArucoVision aruco(model);
  TimedVision vision(aruco);
  SceneRenderer snapshots(model);
  const core::SpinTimeline& tl = motion.reference.timeline;
  // the moments of the prototype figure: grasped, wound up, mid-spin, coasting, then the catch
  const double wanted[6] = {tl.windup_start_s - 0.05, tl.spin_start_s - 0.05, 0.5 * (tl.spin_start_s + tl.release_start_s),
                            tl.return_end_s, -1.0, -1.0};
  std::vector<cv::Mat> tiles;
  core::SpinTask task(model.hand(), params, motion.reference, motion.expert,
                      core::CatchPlan{target_deg * M_PI / 180.0, delay_s});
  long catch_step = -1;
  TrialSetup setup;
  setup.seed = seed;
  setup.vision = &vision;
  setup.target_deg = target_deg;
  setup.max_duration_s = tl.return_end_s + 2.0;
  setup.on_step = [&](long step, SpinModel& m) {
    const double t = step * m.timestep_s();
    bool take = false;
    for (int k = 0; k < 4; ++k) take = take || std::lround(wanted[k] / m.timestep_s()) == step;
    // the catch: as the fingers close, and once the disk is held
    if (catch_step < 0 && !std::isnan(task.fire_time_s())) catch_step = step;
    if (catch_step >= 0 && (step == catch_step + 60 || step == catch_step + 250)) take = true;
    if (take && tiles.size() < 6)
      tiles.push_back(Annotated(snapshots.Render(m), t, m.DiskAngle_rad() * kRadToDeg, m.DiskSpeed_rad_per_s() * kRadToDeg,
                                core::HandPhaseName(task.phase())));
  };
  const TrialResult r = RunTrial(model, params, task, motion.reference.q_rad.row(0).transpose(), setup);

  check.available = true;
  check.target_deg = target_deg;
  check.final_deg = r.outcome.final_deg;
  check.ms_per_frame = vision.ms_per_frame();
  double sq = 0.0;
  for (const core::VisionFrame& f : r.trace.frames) {
    ++check.frames;
    if (!f.detected) {
      ++check.missed;
      continue;
    }
    const long i = std::lround(f.capture_time_s / model.timestep_s());
    const double e = (f.angle_rad - r.trace.disk_angle_rad(std::min<long>(i, r.trace.samples() - 1))) * kRadToDeg;
    sq += e * e;
    check.max_error_deg = std::max(check.max_error_deg, std::abs(e));
  }
  const int found = check.frames - check.missed;
  check.rms_error_deg = found ? std::sqrt(sq / found) : 0.0;
  if (!tiles.empty()) {
    while (tiles.size() % 3) tiles.push_back(cv::Mat(tiles[0].size(), tiles[0].type(), cv::Scalar(255, 255, 255)));
    std::vector<cv::Mat> rows;
    for (size_t i = 0; i < tiles.size(); i += 3) {
      cv::Mat row;
      cv::hconcat(std::vector<cv::Mat>(tiles.begin() + i, tiles.begin() + i + 3), row);
      rows.push_back(row);
    }
    cv::Mat grid;
    cv::vconcat(rows, grid);
    check.filmstrip = FromMat(grid);
  }
  return check;
}

}  // namespace hst::spin
