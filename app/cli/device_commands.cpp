// skilltrainer-cli devices: what can be used as --device, real Falcons found on USB first, then
// every simulated device string; also registers record and guide (record_command.cpp,
// guide_command.cpp).
#include <algorithm>
#include <cstdio>

#include "app/cli/cli_support.h"
#include "app/cli/commands.h"
#include "app/cli/device_cli.h"

namespace hst::cli {

namespace {

void RunDevices(const std::string& assets, bool json) {
  dev::DeviceFactoryOptions options;
  options.assets_dir = assets;
  const std::vector<dev::DeviceListing> list = dev::ListDevices(options);
  if (json) {
    Json devices = Json::array();
    for (const dev::DeviceListing& d : list) {
      devices.push_back({{"device", d.spec},
                         {"kind", d.kind},
                         {"description", d.description},
                         {"available", d.available},
                         {"note", d.note}});
    }
    PrintJson({{"devices", devices}});
    return;
  }
  std::size_t width = 0;
  for (const dev::DeviceListing& d : list) width = std::max(width, d.spec.size());
  for (const dev::DeviceListing& d : list) {
    std::printf("%-*s  %s%s%s%s\n", static_cast<int>(width), d.spec.c_str(), d.description.c_str(),
                d.available ? "" : "  [not available]", d.note.empty() ? "" : "  - ", d.note.c_str());
  }
}

}  // namespace

void RegisterDeviceCommands(CLI::App& app) {
  auto assets = std::make_shared<std::string>(HST_ASSETS_DIR);
  auto json = std::make_shared<bool>(false);
  CLI::App* d = app.add_subcommand("devices", "list haptic devices: real Falcons on USB and every simulated device string");
  d->add_option("--assets", *assets, "assets folder (its gestures/ give the sim:expert:<gesture> strings)")
      ->capture_default_str();
  d->add_flag("--json", *json, "print one JSON object");
  d->callback([assets, json] { RunDevices(*assets, *json); });
  device::RegisterRecordCommand(app);
  device::RegisterGuideCommand(app);
}

}  // namespace hst::cli
