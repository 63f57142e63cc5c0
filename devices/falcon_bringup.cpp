#include "devices/falcon_bringup.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "devices/falcon_usb_device.h"

namespace hst::dev {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

std::string Mm(double m) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f mm", m * 1e3);
  return text;
}

struct Runner {
  FalconUsbDevice& device;
  const FalconBringupOptions& options;
  const FalconBringupProgress& progress;
  FalconBringupReport report;
  DeviceState state;

  void Say(const std::string& line) {
    if (progress) progress(line);
  }

  FalconBringupStep& Add(const std::string& name, const std::string& status, const std::string& detail) {
    report.steps.push_back({name, status, detail, {}});
    Say(name + ": " + status + " - " + detail);
    return report.steps.back();
  }

  bool Failed(const std::string& name, const std::string& detail, const std::string& advice) {
    Add(name, "failed", detail);
    report.stopped_at = name;
    report.advice = advice;
    return false;
  }

  // one servo tick: read, then command f_D_N; false once the device faults
  bool Tick(const Eigen::Vector3d& f_D_N, bool* fresh = nullptr) {
    const bool got = device.Read(&state);
    if (fresh) *fresh = got;
    if (state.health == DeviceHealth::kFault) return false;
    device.WriteForce(f_D_N);
    return true;
  }

  bool FaultStep(const std::string& name) {
    return Failed(name, std::string("the device faulted: ") + state.fault_reason,
                  "check the USB cable and the Falcon's power supply, then run the bring-up again");
  }

  bool Open() {
    std::string error;
    Say("opening the Falcon (a firmware upload can take a few attempts) ...");
    if (!device.Open(&error)) {
      std::string advice = "see README, 'Using a real Falcon', troubleshooting";
      if (error.find("permission") != std::string::npos) advice = "install the udev rule (README, 'Using a real Falcon'), replug, retry";
      if (error.find("firmware") != std::string::npos) advice = "pass the firmware file with --firmware FILE; replug the Falcon's power if uploads keep failing";
      if (error.find("no Novint Falcon") != std::string::npos) advice = "plug the Falcon in (USB and power) and check `skilltrainer-cli falcon probe`";
      return Failed("open", error, advice);
    }
    std::string detail = device.firmware_was_uploaded() ? "firmware uploaded" : "firmware was already running";
    for (const std::string& line : device.open_log()) {
      if (line.find("loaded on attempt") != std::string::npos) detail += " (" + line + ")";
    }
    auto& step = Add("open", "ok", detail);
    step.figures.push_back({"firmware_uploaded", device.firmware_was_uploaded() ? 1.0 : 0.0});
    return true;
  }

  bool Homing() {
    Say(std::string("LED red: ") + device.HomingPrompt());
    const auto start = Clock::now();
    while (device.homing_state() != FalconHomingState::kHomed) {
      if (!Tick(Eigen::Vector3d::Zero())) return FaultStep("homing");
      // the user's time limit covers the gesture; the settle delay after it is the device's
      const FalconHomingState now = device.homing_state();
      const bool gesture_pending = now == FalconHomingState::kHoming || now == FalconHomingState::kUnhomed;
      if (gesture_pending && Seconds(start, Clock::now()) > options.homing_timeout_s) {
        char text[200];
        std::snprintf(text, sizeof text, "the homing gesture was not completed within %.1f s (state: %s)",
                      options.homing_timeout_s, FalconHomingStateName(device.homing_state()));
        return Failed("homing", text,
                      "pull the grip all the way out toward you until it stops, then push it straight back in; the LED "
                      "turns from red to green. Run the bring-up again and do it when asked");
      }
    }
    const double took = Seconds(start, Clock::now());
    char text[96];
    std::snprintf(text, sizeof text, "homed after %.1f s (LED green)", took);
    Add("homing", "ok", text).figures.push_back({"homing_s", took});
    return true;
  }

  bool ZeroForce() {
    Say("zero force: leave the grip where it is");
    int fresh_count = 0;
    double max_speed = 0.0, drift = 0.0;
    Eigen::Vector3d p0 = state.p_D_m;
    bool have_p0 = false;
    for (int k = 0; k < options.zero_force_loops; ++k) {
      bool fresh = false;
      if (!Tick(Eigen::Vector3d::Zero(), &fresh)) return FaultStep("zero_force");
      if (!fresh) continue;
      ++fresh_count;
      if (!have_p0) {
        p0 = state.p_D_m;
        have_p0 = true;
      }
      max_speed = std::max(max_speed, state.v_D_m_per_s.norm());
      drift = std::max(drift, (state.p_D_m - p0).norm());
    }
    const double fresh_fraction = static_cast<double>(fresh_count) / std::max(1, options.zero_force_loops);
    const auto add_figures = [&](FalconBringupStep& s) {
      s.figures = {{"fresh_fraction", fresh_fraction}, {"drift_m", drift}, {"max_speed_m_per_s", max_speed},
                   {"x_m", state.p_D_m.x()}, {"y_m", state.p_D_m.y()}, {"z_m", state.p_D_m.z()}};
    };
    if (fresh_fraction < 0.95) {
      Failed("zero_force", "only " + std::to_string(static_cast<int>(fresh_fraction * 100)) + " % of I/O loops gave a valid reading",
             "use a direct USB port and a good cable; see 'falcon decode' to inspect raw packets");
      add_figures(report.steps.back());
      return false;
    }
    if (max_speed > options.max_still_speed_m_per_s) {
      Failed("zero_force", "with zero force the reading jumped at " + std::to_string(max_speed) + " m/s",
             "the encoders glitch or the grip was thrown: replug the Falcon and home it again");
      add_figures(report.steps.back());
      return false;
    }
    const bool moved = drift > 0.005;
    auto& step = Add("zero_force", moved ? "warning" : "ok",
                     moved ? "the grip moved " + Mm(drift) + " with zero force (held or sagging?)"
                           : "steady with zero force (drift " + Mm(drift) + ")");
    add_figures(step);
    return true;
  }

  bool Force(int axis, double sign) {
    static const char* kAxis[3] = {"x", "y", "z"};
    static const char* kWhere[3][2] = {{"toward you", "away from you"}, {"to your right", "to your left"}, {"up", "down"}};
    const std::string name = std::string("force_") + (sign > 0 ? "+" : "-") + kAxis[axis];
    const char* where = kWhere[axis][sign > 0 ? 0 : 1];
    char text[160];
    std::snprintf(text, sizeof text, "pushing %.1f N %s (%s%s): hold the grip loosely", options.check_force_N, where,
                  sign > 0 ? "+" : "-", kAxis[axis]);
    Say(text);
    for (int k = 0; k < options.rest_loops; ++k) {
      if (!Tick(Eigen::Vector3d::Zero())) return FaultStep(name);
    }
    const Eigen::Vector3d start = state.p_D_m;
    const Eigen::Vector3d unit = sign * Eigen::Vector3d::Unit(axis);
    bool saturated = false;
    const int total = 2 * options.ramp_loops + options.hold_loops;
    double moved_at_hold_end = 0.0;
    for (int k = 0; k < total; ++k) {
      double level = 1.0;
      if (k < options.ramp_loops) level = static_cast<double>(k) / options.ramp_loops;
      if (k >= options.ramp_loops + options.hold_loops) level = static_cast<double>(total - k) / options.ramp_loops;
      if (!Tick(level * options.check_force_N * unit)) return FaultStep(name);
      saturated |= device.stats().last_saturated;
      if (k == options.ramp_loops + options.hold_loops - 1) moved_at_hold_end = (state.p_D_m - start).dot(unit);
    }
    Tick(Eigen::Vector3d::Zero());
    if (moved_at_hold_end < -options.against_m) {
      std::snprintf(text, sizeof text, "pushed %s, the grip moved %s the other way", where, Mm(-moved_at_hold_end).c_str());
      Failed(name, text,
             "an axis sign or frame mismatch: stop using force effects with this Falcon and report this output "
             "(devices/falcon_frames.h documents the transform)");
      report.steps.back().figures = {{"moved_m", moved_at_hold_end}};
      return false;
    }
    if (moved_at_hold_end >= options.against_m) {
      std::snprintf(text, sizeof text, "the grip moved %s %s, the way it was pushed", Mm(moved_at_hold_end).c_str(), where);
    } else {
      std::snprintf(text, sizeof text, "the grip barely moved (%s): held firmly? you should have felt a push %s",
                    Mm(moved_at_hold_end).c_str(), where);
    }
    auto& step = Add(name, saturated ? "warning" : "ok", saturated ? std::string(text) + " (motor commands saturated)" : text);
    step.figures = {{"moved_m", moved_at_hold_end}, {"force_N", options.check_force_N}};
    return true;
  }

  bool LoopRate() {
    Say("measuring the I/O loop rate ...");
    std::vector<double> periods;
    periods.reserve(static_cast<std::size_t>(options.rate_loops));
    const auto start = Clock::now();
    auto last = start;
    for (int k = 0; k < options.rate_loops; ++k) {
      if (!Tick(Eigen::Vector3d::Zero())) return FaultStep("loop_rate");
      const auto now = Clock::now();
      periods.push_back(Seconds(last, now));
      last = now;
    }
    const double total = Seconds(start, last);
    const double rate = total > 0 ? options.rate_loops / total : 0.0;
    std::sort(periods.begin(), periods.end());
    const auto at = [&](double q) { return periods[static_cast<std::size_t>(q * (periods.size() - 1))]; };
    char text[160];
    std::snprintf(text, sizeof text, "%.0f I/O loops per second (period p50 %.0f us, p99 %.0f us, max %.0f us)", rate,
                  at(0.5) * 1e6, at(0.99) * 1e6, periods.back() * 1e6);
    const auto figures = std::vector<std::pair<std::string, double>>{
        {"rate_Hz", rate}, {"period_p50_s", at(0.5)}, {"period_p99_s", at(0.99)}, {"period_max_s", periods.back()}};
    if (rate < options.min_rate_Hz) {
      Failed("loop_rate", text,
             "below 500 Hz forces feel jerky: plug the Falcon into a USB port of the computer itself (not a hub) and "
             "close programs that load the USB bus");
      report.steps.back().figures = figures;
      return false;
    }
    Add("loop_rate", rate < options.good_rate_Hz ? "warning" : "ok", text).figures = figures;
    return true;
  }
};

}  // namespace

FalconBringupReport RunFalconBringup(FalconUsbDevice& device, const FalconBringupOptions& options,
                                     const FalconBringupProgress& progress) {
  Runner r{device, options, progress, {}, {}};
  bool ok = r.Open() && r.Homing() && r.ZeroForce();
  for (int axis = 0; axis < 3 && ok; ++axis) ok = r.Force(axis, +1.0) && r.Force(axis, -1.0);
  ok = ok && r.LoopRate();
  if (r.report.stopped_at != "open") {
    device.Close();
    if (ok) r.Add("close", "ok", "zero force sent, LEDs off, device closed");
  }
  r.report.ok = ok;
  return r.report;
}

}  // namespace hst::dev
