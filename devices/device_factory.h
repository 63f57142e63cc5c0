// Haptic devices by name: what `--device SPEC` on the command line and the app's device picker
// accept, and the listing behind `skilltrainer-cli devices`.
//
//   sim                          the simulated Falcon, nobody holding the grip
//   sim:mouse                    ... held by a hand the UI moves (MouseHand)
//   sim:expert:<gesture>         ... held by the scripted expert performing assets/gestures/<gesture>.json
//                                (or a path to a gesture .json file)
//   sim:novice:<profile>[:<seed>]  ... held by a scripted novice (devices/novice_hand.h profiles)
//   falcon[:<index>]             a real Novint Falcon over USB (index in USB order, default 0)
//   replay:<file>[#<demo>]       plays back a recording (demo: 1-based, for multi-demo files)
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "devices/haptic_device.h"
#include "devices/simulated_falcon.h"

namespace hst::dev {

// clang-format off
struct DeviceFactoryOptions {
  std::string assets_dir;                // where gestures/ is (sim:expert:<name>)
  std::uint64_t seed = 1;                // the expert's variability; a novice's when the spec has none
  int performances = 10;                 // demonstrations the scripted expert prepares (kPerform index)
  SimulatedFalconOptions simulation;     // physics and injected faults of the sim devices
  std::string firmware_path;             // falcon: the Novint firmware file, when none runs yet
  bool replay_loop = false;              // replay: start over at the end
};

struct DeviceListing {
  std::string spec;                      // what to pass as --device
  std::string kind;                      // "falcon", "simulated" or "replay"
  std::string description;               // one line for people
  bool available = true;                 // can be opened now
  std::string note;                      // why not, or what to do (permissions, firmware)
};
// clang-format on

// the device a spec names, not yet opened; throws core::InputError with a sentence naming the
// spec and what is accepted when the spec is unknown or its gesture, profile or file is unusable
std::unique_ptr<HapticDevice> MakeDevice(const std::string& spec, const DeviceFactoryOptions& options);

// real Falcons found on USB (with why one cannot be used), then every simulated device string:
// sim, sim:mouse, sim:expert:<each gesture in assets>, sim:novice:<each profile>
std::vector<DeviceListing> ListDevices(const DeviceFactoryOptions& options);

// the gesture names under assets_dir/gestures (file stems, sorted)
std::vector<std::string> GestureNames(const std::string& assets_dir);

}  // namespace hst::dev
