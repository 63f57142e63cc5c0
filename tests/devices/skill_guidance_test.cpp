// The whole teacher-to-device path on the simulated Falcon: the scripted expert demonstrates,
// the recorder writes the demos, EM models them, GMR reproduces the path, and the PID guides the
// simulated Falcon (no hand on it, as in the paper's Sec. IV.B) along it within a stated error.
#include <gtest/gtest.h>

#include <memory>

#include "core/em.h"
#include "core/gmr_reference.h"
#include "devices/expert_hand.h"
#include "devices/recorder.h"
#include "devices/simulated_falcon.h"
#include "tests/devices/operator_test_support.h"
#include "tests/devices/recording_test_support.h"

namespace hst::dev {
namespace {

using testing::TempFolder;

// five demonstrations that differ as an expert's do: offset, size, tempo
std::vector<core::ReferenceTrajectory> Demonstrations() {
  std::vector<core::ReferenceTrajectory> demos;
  for (int m = 0; m < 5; ++m) {
    const double tempo = 1.0 + 0.05 * (m - 2);
    core::ReferenceTrajectory g = testing::TestGesture(3.0 * tempo, Eigen::Vector3d(0.001 * (m - 2), 0.0005 * m, 0));
    demos.push_back(g);
  }
  return demos;
}

// record the demos through the loop and stack them as (t, x, y, z) rows
Eigen::MatrixXd RecordDemos(const TempFolder& dir, double* mean_duration_s) {
  SimulatedFalcon falcon(SimulatedFalconOptions{}, std::make_unique<ExpertHand>(Demonstrations()));
  falcon.Open(nullptr);
  RecorderOptions ro;
  ro.writer_thread = false;
  Recorder recorder(ro);
  ServoLoop loop(falcon);
  loop.AttachRecorder(&recorder);
  recorder.ArmButton(dir.path().string());
  std::vector<Eigen::RowVector4d> rows;
  double duration_sum = 0.0;
  for (int m = 0; m < 5; ++m) {
    testing::PerformedTrial(loop, m);
    recorder.Pump();
    const testing::RecordingFile file = testing::ReadRecording(dir / ("demo_0" + std::to_string(m + 1) + ".csv"));
    EXPECT_TRUE(file.ok) << file.error;
    for (const auto& r : file.rows) rows.emplace_back(r[0], r[1], r[2], r[3]);
    duration_sum += file.last_t();
  }
  *mean_duration_s = duration_sum / 5;
  Eigen::MatrixXd data(static_cast<Eigen::Index>(rows.size()), 4);
  for (std::size_t i = 0; i < rows.size(); ++i) data.row(static_cast<Eigen::Index>(i)) = rows[i];
  return data;
}

double GuideAlong(const core::ReferenceTrajectory& reference, const core::PidGains& gains, bool* clamped) {
  SimulatedFalcon falcon;  // nobody holds the grip: the device performs alone
  falcon.Open(nullptr);
  ServoLoop loop(falcon);
  loop.SetTrajectory(reference);
  core::GuidanceOptions options;
  options.gains = gains;
  loop.Send(ServoCommand::StartGuidance(options));
  ServoSnapshot s;
  for (int k = 0; k < 20000 && s.guidance.phase != core::GuidancePhase::kDone; ++k) {
    loop.Step(0.001);
    loop.Latest(&s);
  }
  *clamped = s.guidance_gains_clamped;
  EXPECT_EQ(s.guidance.phase, core::GuidancePhase::kDone);
  return s.guidance.follow_rms_error_m;
}

TEST(SkillGuidance, TheSimulatedFalconFollowsTheGmrOfRecordedDemos) {
  TempFolder dir("skill_guidance");
  double duration_s = 0.0;
  const Eigen::MatrixXd data = RecordDemos(dir, &duration_s);
  ASSERT_GT(data.rows(), 5 * 3000);
  core::EmOptions em;
  em.components = 7;
  em.init = core::EmInit::kTimeBins;
  em.reg = 1e-8;
  const core::EmResult fit = core::FitGaussianMixture(data, em);
  const core::ReferenceTrajectory reference = core::ReferenceFromGmr(fit.model, 0.0, duration_s);
  ASSERT_TRUE(reference.has_tube());
  bool clamped = false;
  // stated figures (README): default gains <= 0.3 mm RMS, the paper's gains read in N/cm (Kd
  // clamped to 20 N s/m) <= 0.5 mm; read literally in N/m they cannot move the grip along the path
  const double rms_default = GuideAlong(reference, core::DefaultGuidancePidGains(), &clamped);
  EXPECT_LT(rms_default, 0.3e-3);
  EXPECT_FALSE(clamped);
  const double rms_paper = GuideAlong(reference, core::PaperPidGains(), &clamped);
  EXPECT_LT(rms_paper, 0.5e-3);
  EXPECT_TRUE(clamped);
  const double rms_literal = GuideAlong(reference, core::PaperPidGainsLiteralSi(), &clamped);
  EXPECT_GT(rms_literal, 3e-3);  // 100 times worse than either
  std::printf("GMR guidance RMS: default gains %.3f mm, paper gains (N/cm) %.3f mm, paper gains read as N/m %.1f mm\n",
              1e3 * rms_default, 1e3 * rms_paper, 1e3 * rms_literal);
}

}  // namespace
}  // namespace hst::dev
