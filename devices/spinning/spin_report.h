// The study as files (issue 6 §3, §4): report.md with every table beside the thesis' numbers,
// the tables and traces as CSV, the figures as PNG, and results.json.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/spin_session.h"
#include "devices/spinning/spin_image.h"

namespace hst::spin {

// clang-format off
// what the rendered camera showed in the study, when a GL context was available
struct CameraCheck {
  bool available = false;
  Image filmstrip;                 // snapshots of a rendered catch (phases), with the detected tag
  int frames = 0;                  // camera frames of the rendered closed-loop trial
  int missed = 0;                  // ... without a detected tag
  double rms_error_deg = 0.0;      // aruco angle vs the true angle
  double max_error_deg = 0.0;
  double target_deg = 0.0;         // the trial's phi_d
  double final_deg = 0.0;          // ... and where the disk stopped
  double ms_per_frame = 0.0;       // render + read-back + detection
};
// clang-format on

// one JSON object with the tables (for each catch target at least target_deg, mean_final_deg,
// mean_time_s, mean_error_deg), the ILC curve, the component sweep and the profiles' summaries
std::string SessionJson(const core::SpinSession& session, const CameraCheck& camera, double seconds);

// the Markdown summary, every number beside the thesis'
std::string StudyMarkdown(const core::SpinSession& session, const CameraCheck& camera, double seconds,
                          const std::string& command);

// a trial trace as CSV: t, phase, disk angle and speed (deg, deg/s), q, q_ref, f, f_ref, tau;
// every `every`-th sample (1: the full 1 kHz)
std::string TraceCsv(const core::TrialTrace& trace, int every = 1);

// write the report into `dir` (created if missing); returns the files written (names only)
std::vector<std::string> WriteStudyReport(const core::SpinSession& session, const CameraCheck& camera,
                                          double seconds, const std::string& command, const std::string& dir);

// the learning's files alone (spin fit --out): demos.csv, profile_*.csv, selection.csv and the
// profile and criteria figures; returns the files written
std::vector<std::string> WriteProfiles(const core::SpinSession& session, const std::string& dir);

// the figures on their own (also used by the CLI subcommands)
Image DemoFigure(const core::SpinSession& session);
Image SpinFigure(const core::SpinSession& session);
Image CatchFigure(const core::SpinSession& session);
Image IlcFigure(const core::SpinSession& session);
Image SelectionFigure(const core::SpinSession& session);

}  // namespace hst::spin
