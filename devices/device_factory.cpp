#include "devices/device_factory.h"

#include <algorithm>
#include <filesystem>
#include <utility>

#include "core/error.h"
#include "core/gesture.h"
#include "devices/expert_hand.h"
#include "devices/falcon_usb_device.h"
#include "devices/mouse_hand.h"
#include "devices/novice_hand.h"
#include "devices/replay_device.h"

namespace hst::dev {

namespace {

constexpr const char* kAccepted =
    "use sim, sim:mouse, sim:expert:<gesture>, sim:novice:<profile>[:<seed>], falcon[:<index>] or "
    "replay:<file>[#<demo>] (skilltrainer-cli devices lists them)";

[[noreturn]] void Reject(const std::string& spec, const std::string& why) {
  throw core::InputError("device '" + spec + "': " + why + "; " + kAccepted);
}

// split on ':' (at most `parts` pieces: the last keeps any further ':')
std::vector<std::string> Split(const std::string& s, std::size_t parts) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  while (out.size() + 1 < parts) {
    const std::size_t colon = s.find(':', begin);
    if (colon == std::string::npos) break;
    out.push_back(s.substr(begin, colon - begin));
    begin = colon + 1;
  }
  out.push_back(s.substr(begin));
  return out;
}

bool ParseCount(const std::string& text, long max, long* value) {
  if (text.empty() || text.size() > 12 || !std::all_of(text.begin(), text.end(), ::isdigit)) return false;
  *value = std::stol(text);
  return *value <= max;
}

std::string ProfileNames() {
  std::string names;
  for (const NoviceProfile& p : NoviceProfiles()) names += (names.empty() ? "" : ", ") + p.name;
  return names;
}

std::unique_ptr<HapticDevice> MakeNovice(const std::string& spec, const std::string& rest,
                                         const DeviceFactoryOptions& options) {
  const std::vector<std::string> parts = Split(rest, 2);
  NoviceProfile profile;
  if (parts[0].empty() || !NoviceProfileByName(parts[0], &profile)) {
    Reject(spec, "no novice profile '" + parts[0] + "' (profiles: " + ProfileNames() + ")");
  }
  long seed = static_cast<long>(options.seed);
  if (parts.size() > 1 && !ParseCount(parts[1], 1L << 40, &seed)) {
    Reject(spec, "the novice's seed must be a whole number, got '" + parts[1] + "'");
  }
  return std::make_unique<SimulatedFalcon>(options.simulation,
                                           std::make_unique<NoviceHand>(profile, static_cast<std::uint64_t>(seed)));
}

// a gesture name under assets_dir/gestures, or a path to a gesture file
std::string GesturePath(const std::string& spec, const std::string& name, const DeviceFactoryOptions& options) {
  if (name.empty()) Reject(spec, "no gesture given");
  const bool is_path = name.find('/') != std::string::npos || std::filesystem::path(name).extension() == ".json";
  if (is_path) return name;
  const std::filesystem::path file = std::filesystem::path(options.assets_dir) / "gestures" / (name + ".json");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    std::string names;
    for (const std::string& g : GestureNames(options.assets_dir)) names += (names.empty() ? "" : ", ") + g;
    Reject(spec, "no gesture '" + name + "' in " + (std::filesystem::path(options.assets_dir) / "gestures").string() +
                     " (gestures: " + (names.empty() ? "none" : names) + ")");
  }
  return file.string();
}

// the expert's demonstrations drawn before the run (nothing allocates on the servo thread):
// demo i follows core::PlanPerformance with core::DemoSeed(seed, i), as `gesture perform` does
std::unique_ptr<HapticDevice> MakeExpert(const std::string& spec, const std::string& name,
                                         const DeviceFactoryOptions& options) {
  const core::Gesture gesture = core::LoadGesture(GesturePath(spec, name, options));
  if (options.performances < 1) Reject(spec, "the scripted expert needs at least one performance to prepare");
  std::vector<core::ReferenceTrajectory> performances;
  for (int i = 0; i < options.performances; ++i) {
    const core::GesturePath path = core::PlanPerformance(gesture, core::HumanVariability{}, core::DemoSeed(options.seed, i));
    const core::Performance sampled = path.Sample(1000.0);
    performances.push_back(core::ReferenceTrajectory::FromSamples(sampled.t_s, sampled.p_m));
  }
  return std::make_unique<SimulatedFalcon>(options.simulation, std::make_unique<ExpertHand>(std::move(performances)));
}

// replay:<file>[#<demo>]
std::unique_ptr<HapticDevice> MakeReplay(const std::string& spec, const DeviceFactoryOptions& options) {
  std::string file = spec.substr(7);
  long demo = 0;
  const std::size_t hash = file.rfind('#');
  if (hash != std::string::npos) {
    if (!ParseCount(file.substr(hash + 1), 1000000, &demo) || demo < 1) {
      Reject(spec, "the demo after '#' must be a number from 1, got '" + file.substr(hash + 1) + "'");
    }
    file.resize(hash);
  }
  if (file.empty()) Reject(spec, "no file given");
  ReplayOptions replay;
  replay.loop = options.replay_loop;
  return std::make_unique<ReplayDevice>(LoadReplayTrack(file, static_cast<int>(demo), replay), replay);
}

}  // namespace

std::vector<std::string> GestureNames(const std::string& assets_dir) {
  std::vector<std::string> names;
  std::error_code ec;
  const std::filesystem::path folder = std::filesystem::path(assets_dir) / "gestures";
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    if (entry.is_regular_file(ec) && entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::unique_ptr<HapticDevice> MakeDevice(const std::string& spec, const DeviceFactoryOptions& options) {
  if (spec == "sim") return std::make_unique<SimulatedFalcon>(options.simulation);
  if (spec == "sim:mouse") return std::make_unique<SimulatedFalcon>(options.simulation, std::make_unique<MouseHand>());
  if (spec.rfind("sim:expert:", 0) == 0 || spec == "sim:expert") {
    return MakeExpert(spec, spec.size() > 11 ? spec.substr(11) : "", options);
  }
  if (spec.rfind("sim:novice:", 0) == 0 || spec == "sim:novice") {
    return MakeNovice(spec, spec.size() > 11 ? spec.substr(11) : "", options);
  }
  if (spec == "falcon" || spec.rfind("falcon:", 0) == 0) {
    long index = 0;
    if (spec.size() > 7 && !ParseCount(spec.substr(7), 64, &index)) {
      Reject(spec, "the Falcon index must be a number 0..64, got '" + spec.substr(7) + "'");
    }
    FalconUsbOptions falcon;
    falcon.index = static_cast<int>(index);
    falcon.firmware_path = options.firmware_path;
    return std::make_unique<FalconUsbDevice>(falcon);
  }
  if (spec.rfind("replay:", 0) == 0) return MakeReplay(spec, options);
  Reject(spec, spec.empty() ? "no device given" : "unknown device");
}

std::vector<DeviceListing> ListDevices(const DeviceFactoryOptions& options) {
  std::vector<DeviceListing> list;
  std::string usb_error;
  const std::vector<FalconUsbInfo> falcons = ListFalcons(&usb_error);
  for (const FalconUsbInfo& f : falcons) {
    DeviceListing d;
    d.spec = "falcon:" + std::to_string(f.index);
    d.kind = "falcon";
    d.description = "Novint Falcon on USB bus " + std::to_string(f.bus) + " address " + std::to_string(f.address) +
                    " (port " + f.port_path + "), firmware " + FalconFirmwareStateName(f.firmware);
    d.available = f.permissions_ok;
    d.note = f.note;
    list.push_back(d);
  }
  if (falcons.empty()) {
    DeviceListing d;
    d.spec = "falcon";
    d.kind = "falcon";
    d.description = "Novint Falcon over USB";
    d.available = false;
    d.note = usb_error.empty() ? "no Falcon found on USB (plugged in and powered?)" : usb_error;
    list.push_back(d);
  }
  list.push_back({"sim", "simulated", "simulated Falcon, nobody holding the grip", true, ""});
  list.push_back({"sim:mouse", "simulated", "simulated Falcon held by a hand the mouse moves", true, ""});
  for (const std::string& g : GestureNames(options.assets_dir)) {
    list.push_back({"sim:expert:" + g, "simulated", "scripted expert performing the gesture '" + g + "'", true, ""});
  }
  for (const NoviceProfile& p : NoviceProfiles()) {
    list.push_back({"sim:novice:" + p.name, "simulated",
                    "scripted novice, profile '" + p.name + "' (add :<seed> for another novice of this kind)", true,
                    ""});
  }
  list.push_back({"replay:<file>[#<demo>]", "replay", "plays a recording (or one demo of a demo set) back as device input",
                  true, ""});
  return list;
}

}  // namespace hst::dev
