// The first-day check of a real Falcon, step by step, stopping at the first problem:
//   open        find the device, upload the firmware if needed (with retries)
//   homing      the user pulls the grip out and pushes it in (red LED -> green)
//   zero_force  with zero force the readings are steady and plausible
//   force ±x ±y ±z  a gentle push (1 N) along each axis of the project frame: the grip, held
//               loosely, must not move against the push (that would be a frame or sign error)
//   loop_rate   I/O loops per second and their period spread (expect about 1 kHz)
//   close       zero force, LEDs off
// `skilltrainer-cli falcon bringup` prints the report; the procedure lives here so that it is
// tested against the emulated Falcon.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace hst::dev {

class FalconUsbDevice;

// clang-format off
struct FalconBringupOptions {
  double homing_timeout_s = 60.0;            // wall-clock time the user has for the gesture
  int zero_force_loops = 1000;               // about 1 s at 1 kHz
  double max_still_speed_m_per_s = 0.5;      // faster with zero force: glitching encoders or runaway
  double check_force_N = 1.0;                // the gentle push
  int ramp_loops = 100;                      // ramp up and down, each
  int hold_loops = 300;
  int rest_loops = 300;                      // zero force between axes
  double against_m = 0.002;                  // moving this far against the push fails the check
  int rate_loops = 2000;
  double min_rate_Hz = 500.0;                // below: jerky forces (falconunity's experience)
  double good_rate_Hz = 900.0;               // below: a warning
};

struct FalconBringupStep {
  std::string name;                          // "open", "homing", "zero_force", "force_+x", ...
  std::string status;                        // "ok", "warning" or "failed"
  std::string detail;                        // a sentence for the user
  std::vector<std::pair<std::string, double>> figures;  // measured values, SI units in the key
};

struct FalconBringupReport {
  bool ok = false;                           // no step failed
  std::vector<FalconBringupStep> steps;      // in order, up to the failed one
  std::string stopped_at;                    // name of the failed step, empty when ok
  std::string advice;                        // what to do about the failure
};
// clang-format on

using FalconBringupProgress = std::function<void(const std::string&)>;

FalconBringupReport RunFalconBringup(FalconUsbDevice& device, const FalconBringupOptions& options = {},
                                     const FalconBringupProgress& progress = {});

}  // namespace hst::dev
