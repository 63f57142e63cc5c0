// skilltrainer-cli falcon probe | bringup: find Falcons on the USB bus, and walk a user through
// a Falcon's first start (firmware, homing, zero force, gentle force per axis, loop rate).
// `--simulate` runs the same procedure against the emulated Falcon (devices/falcon_usb_emulator.h).
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "app/cli/falcon_cli.h"
#include "devices/falcon_bringup.h"
#include "devices/falcon_usb_device.h"
#include "devices/falcon_usb_emulator.h"

namespace hst::cli::falcon {
namespace {

const std::string kUdevRule = std::string(HST_ASSETS_DIR) + "/udev/40-novint-falcon.rules";

std::vector<std::string> NextSteps(const std::vector<dev::FalconUsbInfo>& falcons, const std::string& error) {
  std::vector<std::string> steps;
  if (!error.empty()) {
    steps.push_back("USB is not accessible here: run this on the computer the Falcon is plugged into");
    return steps;
  }
  if (falcons.empty()) {
    steps.push_back("plug the Falcon in (USB cable and its power supply), then run `skilltrainer-cli falcon probe` again;"
                    " `lsusb` should list 0403:cb48");
    return steps;
  }
  for (const auto& f : falcons) {
    const std::string who = "falcon:" + std::to_string(f.index);
    if (!f.permissions_ok) {
      steps.push_back(who + ": install the udev rule: sudo install -m 644 " + kUdevRule +
                      " /etc/udev/rules.d/ && sudo udevadm control --reload-rules && sudo udevadm trigger; then replug");
    } else if (f.firmware == dev::FalconFirmwareState::kNotLoaded) {
      steps.push_back(who + ": run `skilltrainer-cli falcon bringup --index " + std::to_string(f.index) +
                      " --firmware FILE` (FILE: Novint's firmware, e.g. nvent_firmware.bin from the Novint driver/SDK or "
                      "libnifalcon's firmware/ folder)");
    } else if (f.firmware == dev::FalconFirmwareState::kRunning) {
      steps.push_back(who + ": firmware runs; run `skilltrainer-cli falcon bringup --index " + std::to_string(f.index) +
                      "` once, then use the device string " + who);
    } else {
      steps.push_back(who + ": " + f.note);
    }
  }
  return steps;
}

void RunProbe(bool json) {
  std::string error;
  const std::vector<dev::FalconUsbInfo> falcons = dev::ListFalcons(&error);
  const std::vector<std::string> steps = NextSteps(falcons, error);
  nlohmann::json list = nlohmann::json::array();
  for (const auto& f : falcons) {
    list.push_back({{"index", f.index},
                    {"device", "falcon:" + std::to_string(f.index)},
                    {"bus", f.bus},
                    {"address", f.address},
                    {"port", f.port_path},
                    {"permissions_ok", f.permissions_ok},
                    {"firmware", dev::FalconFirmwareStateName(f.firmware)},
                    {"note", f.note}});
  }
  if (json) {
    PrintJson({{"usb_available", error.empty()},
               {"error", error},
               {"vendor_id", "0x0403"},
               {"product_id", "0xcb48"},
               {"falcons", list},
               {"next_steps", steps}});
  } else {
    if (!error.empty()) std::printf("cannot search USB: %s\n", error.c_str());
    else std::printf("Novint Falcons on the USB bus (VID 0x0403, PID 0xCB48): %zu\n", falcons.size());
    for (const auto& f : falcons) {
      std::printf("  falcon:%d  bus %d address %d (port %s)  permissions: %s  firmware: %s%s%s\n", f.index, f.bus,
                  f.address, f.port_path.c_str(), f.permissions_ok ? "ok" : "DENIED",
                  dev::FalconFirmwareStateName(f.firmware), f.note.empty() ? "" : "  - ", f.note.c_str());
    }
    for (const auto& s : steps) std::printf("next: %s\n", s.c_str());
  }
  if (!error.empty()) throw std::runtime_error("falcon probe: " + error);
}

struct BringupArgs {
  std::string firmware;
  int index = 0;
  bool simulate = false;
  std::string fault = "none";
  double homing_timeout_s = 60.0;
  bool json = false;
};

void RunBringup(const BringupArgs& a) {
  dev::FalconUsbOptions options;
  options.index = a.index;
  options.firmware_path = a.firmware;

  // the emulated Falcon stands in for the hardware with --simulate
  dev::FalconUsbEmulator* emulator = nullptr;
  std::unique_ptr<dev::FalconUsbDevice> device;
  if (a.simulate) {
    dev::FalconEmulatorOptions e;
    e.firmware_running = a.firmware.empty();  // as if not power-cycled since the last upload
    e.user_homes = a.fault != "no-homing";
    e.reversed_motors = a.fault == "reversed-motors";
    e.permission_denied = a.fault == "no-permission";
    if (a.fault == "flaky-firmware") e.silent_handshakes = 150;
    auto transport = std::make_unique<dev::FalconUsbEmulator>(e);
    emulator = transport.get();
    device = std::make_unique<dev::FalconUsbDevice>(options, std::move(transport));
  } else {
    if (a.fault != "none") throw CLI::ValidationError("--simulate-fault", "needs --simulate");
    device = std::make_unique<dev::FalconUsbDevice>(options);
  }

  dev::FalconBringupOptions bringup;
  bringup.homing_timeout_s = a.homing_timeout_s;
  FILE* progress_out = a.json ? stderr : stdout;
  const dev::FalconBringupReport report = dev::RunFalconBringup(*device, bringup, [&](const std::string& line) {
    std::fprintf(progress_out, "%s\n", line.c_str());
    std::fflush(progress_out);
    if (emulator && a.fault == "unplug" && line.rfind("pushing", 0) == 0) emulator->Unplug();
  });

  nlohmann::json steps = nlohmann::json::array();
  for (const auto& s : report.steps) {
    nlohmann::json figures = nlohmann::json::object();
    for (const auto& [key, value] : s.figures) figures[key] = value;
    steps.push_back({{"name", s.name}, {"status", s.status}, {"detail", s.detail}, {"figures", figures}});
  }
  if (a.json) {
    PrintJson({{"ok", report.ok},
               {"simulated", a.simulate},
               {"stopped_at", report.stopped_at},
               {"advice", report.advice},
               {"steps", steps}});
  } else {
    if (report.ok) {
      std::printf("\nbring-up passed: the Falcon is ready (device string falcon:%d)%s\n", a.index,
                  a.simulate ? "; simulated, so the loop rate is the emulator's, not USB's" : "");
    } else {
      std::printf("\nbring-up stopped at '%s'\n", report.stopped_at.c_str());
    }
    for (const auto& s : report.steps) std::printf("  %-11s %-8s %s\n", s.name.c_str(), s.status.c_str(), s.detail.c_str());
  }
  if (!report.ok) throw std::runtime_error("bring-up stopped at '" + report.stopped_at + "': " + report.advice);
}

}  // namespace

void RegisterFalconDeviceCommands(CLI::App& falcon) {
  auto probe_json = std::make_shared<bool>(false);
  CLI::App* probe = falcon.add_subcommand("probe", "list Falcons on the USB bus, permissions, firmware, next steps");
  probe->add_flag("--json", *probe_json, "print one JSON object");
  probe->callback([probe_json] { RunProbe(*probe_json); });

  auto args = std::make_shared<BringupArgs>();
  CLI::App* bringup = falcon.add_subcommand(
      "bringup", "first start of a Falcon: firmware, homing, zero force, gentle force per axis, loop rate");
  bringup->add_option("--firmware", args->firmware, "Novint firmware image (needed when none runs yet; not shipped)");
  bringup->add_option("--index", args->index, "which Falcon (see `falcon probe`)")->capture_default_str();
  bringup->add_flag("--simulate", args->simulate, "run against the emulated Falcon instead of USB");
  bringup->add_option("--simulate-fault", args->fault, "with --simulate: a failure to rehearse")
      ->check(CLI::IsMember({"none", "no-homing", "unplug", "reversed-motors", "flaky-firmware", "no-permission"}))
      ->capture_default_str();
  bringup->add_option("--homing-timeout", args->homing_timeout_s, "seconds allowed for the homing gesture")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  bringup->add_flag("--json", args->json, "print one JSON object (progress goes to stderr)");
  bringup->callback([args] { RunBringup(*args); });
}

}  // namespace hst::cli::falcon
