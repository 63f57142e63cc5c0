// Device strings: what each makes, clear errors for what it does not know, and the listing.
#include "devices/device_factory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "core/error.h"
#include "devices/novice_hand.h"
#include "devices/simulated_falcon.h"
#include "tests/devices/recording_test_support.h"

namespace hst::dev {
namespace {

std::string ErrorOf(const std::string& spec, const DeviceFactoryOptions& options = {}) {
  try {
    MakeDevice(spec, options);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DeviceFactory, MakesTheSimulatedDevices) {
  auto sim = MakeDevice("sim", {});
  auto* falcon = dynamic_cast<SimulatedFalcon*>(sim.get());
  ASSERT_NE(falcon, nullptr);
  EXPECT_EQ(falcon->hand(), nullptr);
  EXPECT_EQ(sim->Spec().name, "Novint Falcon (simulated)");

  auto mouse = MakeDevice("sim:mouse", {});
  EXPECT_STREQ(dynamic_cast<SimulatedFalcon*>(mouse.get())->hand()->kind(), "mouse");

  auto novice = MakeDevice("sim:novice:quick:7", {});
  auto* hand = dynamic_cast<NoviceHand*>(dynamic_cast<SimulatedFalcon*>(novice.get())->hand());
  ASSERT_NE(hand, nullptr);
  EXPECT_EQ(hand->profile().name, "quick");
  std::string error;
  EXPECT_TRUE(novice->Open(&error));
}

TEST(DeviceFactory, TheSimulationOptionsReachTheDevice) {
  DeviceFactoryOptions options;
  options.simulation.faults.unplug_at_s = 0.5;
  auto sim = MakeDevice("sim:novice:average", options);
  EXPECT_EQ(dynamic_cast<SimulatedFalcon*>(sim.get())->options().faults.unplug_at_s, 0.5);
}

TEST(DeviceFactory, UnknownStringsGetAnErrorThatSaysWhatWorks) {
  const std::string unknown = ErrorOf("phantom");
  EXPECT_NE(unknown.find("device 'phantom': unknown device"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("sim:expert:<gesture>"), std::string::npos) << unknown;
  EXPECT_NE(ErrorOf("sim:novice:genius").find("profiles: average, quick"), std::string::npos);
  EXPECT_NE(ErrorOf("sim:novice:average:lots").find("seed must be a whole number"), std::string::npos);
  EXPECT_NE(ErrorOf("falcon:first").find("index must be a number"), std::string::npos);
  EXPECT_NE(ErrorOf("").find("no device given"), std::string::npos);
}

TEST(DeviceFactory, MakesARealFalconThatExplainsWhyItCannotOpen) {
  auto falcon = MakeDevice("falcon:0", {});
  ASSERT_NE(falcon, nullptr);
  std::string error;
  // no Falcon is attached to this machine: Open fails with a sentence, never a crash
  if (!falcon->Open(&error)) {
    EXPECT_FALSE(error.empty());
  }
  falcon->Close();
}

TEST(DeviceFactory, ListsEverySimulatedStringAndTheFalconSlot) {
  testing::TempFolder assets("factory_assets");
  std::filesystem::create_directories(assets.path() / "gestures");
  for (const char* name : {"wave", "circle"}) std::ofstream(assets / ("gestures/" + std::string(name) + ".json")) << "{}";
  std::ofstream(assets / "gestures/notes.txt") << "not a gesture";
  DeviceFactoryOptions options;
  options.assets_dir = assets.path().string();
  EXPECT_EQ(GestureNames(options.assets_dir), (std::vector<std::string>{"circle", "wave"}));
  const std::vector<DeviceListing> list = ListDevices(options);
  std::vector<std::string> specs;
  for (const DeviceListing& d : list) specs.push_back(d.spec);
  for (const char* expected : {"sim", "sim:mouse", "sim:expert:circle", "sim:expert:wave", "sim:novice:average",
                               "sim:novice:visual"}) {
    EXPECT_NE(std::find(specs.begin(), specs.end(), expected), specs.end()) << expected;
  }
  EXPECT_GE(std::count_if(list.begin(), list.end(), [](const DeviceListing& d) { return d.kind == "falcon"; }), 1);
  EXPECT_EQ(std::count_if(specs.begin(), specs.end(), [](const std::string& s) { return s.rfind("sim:novice:", 0) == 0; }),
            7);
}

}  // namespace
}  // namespace hst::dev
