// skilltrainer-cli falcon ...: runs the real binary (HST_CLI_PATH) and checks the JSON keys,
// the values that can be checked by round trips, and the exit codes (0 ok, 1 failure, 2 usage,
// 3 bad input).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct Result {
  int code = -1;
  std::string out;
  std::string err;
  nlohmann::json json() const {
    try {
      return nlohmann::json::parse(out);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not JSON: " << e.what() << "\n" << out;
      return {};
    }
  }
};

Result RunCli(const std::string& args) {
  const auto err_path = std::filesystem::temp_directory_path() /
                        ("hst_falcon_cli_err_" + std::to_string(::getpid()) + ".txt");
  const std::string cmd = std::string(HST_CLI_PATH) + " " + args + " 2>" + err_path.string();
  Result r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(err_path);
  r.err.assign(std::istreambuf_iterator<char>(err), std::istreambuf_iterator<char>());
  std::filesystem::remove(err_path);
  return r;
}

void ExpectKeys(const nlohmann::json& j, std::initializer_list<const char*> keys) {
  for (const char* k : keys) EXPECT_TRUE(j.contains(k)) << "missing key '" << k << "' in " << j.dump();
}

TEST(FalconCli, EncodeCommandsRoundTripsThroughDecode) {
  const Result r = RunCli("falcon encode --commands 1,-2,300 --leds red,blue --homing --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = r.json();
  ExpectKeys(j, {"hex", "ascii", "commands_requested", "commands", "saturated", "scale", "leds", "homing"});
  EXPECT_EQ(j["hex"].get<std::string>().size(), 32u);
  EXPECT_EQ(j["commands"], nlohmann::json({1, -2, 300}));
  EXPECT_FALSE(j["saturated"].get<bool>());

  const Result d = RunCli("falcon decode --host --json " + j["hex"].get<std::string>());
  ASSERT_EQ(d.code, 0) << d.err;
  const auto p = d.json()["packets"][0];
  EXPECT_TRUE(p["valid"].get<bool>());
  EXPECT_EQ(p["commands"], nlohmann::json({1, -2, 300}));
  EXPECT_EQ(p["leds"], nlohmann::json({"red", "blue"}));
  EXPECT_TRUE(p["homing"].get<bool>());
}

TEST(FalconCli, EncodeClampsWithoutWrapping) {
  const Result r = RunCli("falcon encode --commands 40000,0,-80000 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = r.json();
  EXPECT_TRUE(j["saturated"].get<bool>());
  EXPECT_EQ(j["commands"], nlohmann::json({16384, 0, -32767}));
  EXPECT_DOUBLE_EQ(j["commands_requested"][0].get<double>(), 40000.0);

  const Result f = RunCli("falcon encode --forces 1e9,-2e9,5e8 --at 0.01,-0.02,0.005 --json");
  ASSERT_EQ(f.code, 0) << f.err;
  const auto k = f.json();
  ExpectKeys(k, {"hex", "torques", "force", "position", "frame", "commands"});
  EXPECT_TRUE(k["saturated"].get<bool>());
  for (int i = 0; i < 3; ++i) {
    const double req = k["commands_requested"][i].get<double>();
    const int sent = k["commands"][i].get<int>();
    EXPECT_LE(std::abs(sent), 32767);
    if (std::abs(req) > 1e3) {
      EXPECT_EQ(sent > 0, req > 0) << "motor " << i << " wrapped";
    }
  }
}

TEST(FalconCli, EncodeUsageAndInputErrors) {
  EXPECT_EQ(RunCli("falcon encode").code, 2);
  EXPECT_EQ(RunCli("falcon encode --commands 1,2,3 --torques 1,2,3").code, 2);
  EXPECT_EQ(RunCli("falcon encode --forces 1,2,3").code, 2);  // --at missing
  const Result bad = RunCli("falcon encode --commands 1,2");
  EXPECT_EQ(bad.code, 3);
  EXPECT_NE(bad.err.find("--commands"), std::string::npos) << bad.err;
  EXPECT_EQ(RunCli("falcon encode --commands 1,2,3 --leds purple").code, 3);
  EXPECT_EQ(RunCli("falcon encode --torques 1,x,3").code, 3);
}

TEST(FalconCli, DecodeShowsValidityAndResynchronisation) {
  // a cut frame, a good one, one with an '@' status byte, a good one
  const Result r = RunCli(
      "falcon decode --json 3c414141 3c4a464b50414141414141414141413e 3c414141414141414141414141407a3e "
      "3c424141414141414141414141b1413e");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = r.json();
  ExpectKeys(j, {"direction", "packets", "stream"});
  const auto& p = j["packets"];
  ASSERT_EQ(p.size(), 4u);
  EXPECT_FALSE(p[0]["valid"].get<bool>());
  EXPECT_NE(p[0]["error"].get<std::string>().find("short"), std::string::npos);
  EXPECT_TRUE(p[1]["valid"].get<bool>());
  ExpectKeys(p[1], {"encoders", "homing_status", "homed", "buttons"});
  EXPECT_EQ(p[1]["encoders"][0].get<int>(), -1447);
  EXPECT_FALSE(p[2]["valid"].get<bool>());
  EXPECT_EQ(p[2]["error_byte"].get<int>(), 13);
  EXPECT_TRUE(p[3]["valid"].get<bool>());
  EXPECT_EQ(p[3]["buttons"].get<int>(), 0);
  EXPECT_EQ(p[3]["homing_status"].get<int>(), 0x7);  // status byte 0xb1 = 0x41 + (7 << 4)
  EXPECT_TRUE(p[3]["homed"].get<bool>());
  EXPECT_EQ(p[3]["encoders"][0].get<int>(), 1);
  std::vector<std::string> kinds;
  for (const auto& e : j["stream"]["events"]) kinds.push_back(e["kind"]);
  EXPECT_EQ(kinds, (std::vector<std::string>{"bad_frame", "report", "bad_frame", "skipped", "report"}));
  EXPECT_EQ(j["stream"]["reports"].get<int>(), 2);
}

TEST(FalconCli, DecodeRejectsNonHex) {
  const Result r = RunCli("falcon decode 3c4g");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("not a hex digit"), std::string::npos) << r.err;
  EXPECT_EQ(RunCli("falcon decode").code, 2);
}

TEST(FalconCli, DecodeStripsUsbStatusBytes) {
  const Result r = RunCli("falcon decode --usb --json 31603c41414141414141414141414141413e");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.json()["packets"][0]["valid"].get<bool>());
}

TEST(FalconCli, IkThenFkRoundTrips) {
  const Result ik = RunCli("falcon ik --position 0.01,-0.02,0.015 --json");
  ASSERT_EQ(ik.code, 0) << ik.err;
  const auto j = ik.json();
  ExpectKeys(j, {"frame", "position", "position_nifalcon", "reachable", "arms", "encoders", "jacobian", "joint_jacobian"});
  ASSERT_EQ(j["arms"].size(), 3u);
  for (const auto& arm : j["arms"]) ExpectKeys(arm, {"theta1", "theta2", "theta3"});
  ASSERT_EQ(j["jacobian"].size(), 3u);
  EXPECT_EQ(j["jacobian"][0].size(), 3u);

  const auto& e = j["encoders"];
  const Result fk = RunCli("falcon fk --json --encoders " + std::to_string(e[0].get<int>()) + "," +
                        std::to_string(e[1].get<int>()) + "," + std::to_string(e[2].get<int>()));
  ASSERT_EQ(fk.code, 0) << fk.err;
  const auto k = fk.json();
  ExpectKeys(k, {"position", "iterations", "converged", "residual", "encoders"});
  EXPECT_TRUE(k["converged"].get<bool>());
  EXPECT_NEAR(k["position"][0].get<double>(), 0.01, 1e-4);
  EXPECT_NEAR(k["position"][1].get<double>(), -0.02, 1e-4);
  EXPECT_NEAR(k["position"][2].get<double>(), 0.015, 1e-4);
}

TEST(FalconCli, NifalconFrameIsTheLibrarysOwn) {
  // the project origin is nifalcon (0, 0, 0.120); x toward the user is nifalcon z
  const Result a = RunCli("falcon ik --position 0.01,0,0 --json");
  const Result b = RunCli("falcon ik --position 0,0,0.13 --frame nifalcon --json");
  ASSERT_EQ(a.code, 0);
  ASSERT_EQ(b.code, 0);
  EXPECT_EQ(a.json()["encoders"], b.json()["encoders"]);
  EXPECT_NEAR(a.json()["position_nifalcon"][2].get<double>(), 0.13, 1e-12);

  const Result t1 = RunCli("falcon torque --position 0.01,0.005,-0.01 --force 1,0,0 --json");
  const Result t2 = RunCli("falcon torque --position 0.005,-0.01,0.13 --force 0,0,1 --frame nifalcon --json");
  ASSERT_EQ(t1.code, 0) << t1.err;
  ASSERT_EQ(t2.code, 0) << t2.err;
  ExpectKeys(t1.json(), {"torques", "commands", "commands_requested", "saturated", "jacobian"});
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(t1.json()["torques"][i].get<double>(), t2.json()["torques"][i].get<double>(), 1e-12);
  }
  EXPECT_EQ(RunCli("falcon ik --position 0,0,0 --frame chai").code, 3);
}

TEST(FalconCli, NifalconFrameReproducesLibnifalconsNumbers) {
  // reference numbers computed by libnifalcon f7c727a's own kinematics code (IK, getTheta, and
  // Newton on its IK for FK; see tests/devices/falcon_nifalcon_reference_test.cpp for how)
  const Result centre = RunCli("falcon ik --position 0,0,0.12 --frame nifalcon --json");
  ASSERT_EQ(centre.code, 0) << centre.err;
  const auto c = centre.json();
  EXPECT_EQ(c["encoders"], nlohmann::json({-304, -304, -304}));
  for (const auto& arm : c["arms"]) {
    EXPECT_NEAR(arm["theta1"].get<double>(), 0.4174482307, 1e-8);
    EXPECT_NEAR(arm["theta2"].get<double>(), 2.2697699334, 1e-8);
    EXPECT_NEAR(arm["theta3"].get<double>(), 1.5894315517, 1e-8);
  }
  // the project frame's origin is the same point
  EXPECT_EQ(RunCli("falcon ik --position 0,0,0 --json").json()["encoders"], c["encoders"]);

  const Result off = RunCli("falcon ik --position 0.02,-0.015,0.135 --frame nifalcon --json");
  ASSERT_EQ(off.code, 0) << off.err;
  const auto o = off.json();
  EXPECT_EQ(o["encoders"], nlohmann::json({379, -299, 132}));
  // d theta1 / d position: central differences of libnifalcon's IK
  const double G[3][3] = {{5.75038802, -10.35295045, 12.17957717},
                          {-7.88226909, 0.20842977, 14.82798858},
                          {9.93888629, 4.54867127, 13.15810860}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(o["joint_jacobian"][i][j].get<double>(), G[i][j], 2e-6) << i << "," << j;

  const Result fk = RunCli("falcon fk --encoders 379,-299,132 --frame nifalcon --json");
  ASSERT_EQ(fk.code, 0) << fk.err;
  const auto k = fk.json();
  EXPECT_TRUE(k["converged"].get<bool>());
  EXPECT_NEAR(k["position"][0].get<double>(), 0.020024145195, 1e-8);
  EXPECT_NEAR(k["position"][1].get<double>(), -0.014998099540, 1e-8);
  EXPECT_NEAR(k["position"][2].get<double>(), 0.135002461528, 1e-8);
  // the same counts in the project frame: x toward the user is z_N - 0.120
  const auto d = RunCli("falcon fk --encoders 379,-299,132 --json").json();
  EXPECT_NEAR(d["position"][0].get<double>(), 0.015002461528, 1e-8);
  EXPECT_NEAR(d["position"][1].get<double>(), 0.020024145195, 1e-8);
  EXPECT_NEAR(d["position"][2].get<double>(), -0.014998099540, 1e-8);

  // 1 N up at the centre: tau = G^-T F with G the central differences of libnifalcon's IK
  const auto t = RunCli("falcon torque --position 0,0,0 --force 0,0,1 --json").json();
  const double tau[3] = {-0.0571887016, 0.0137740678, 0.0434146337};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(t["torques"][i].get<double>(), tau[i], 1e-8) << i;
  EXPECT_EQ(t["commands"], nlohmann::json({572, -138, -434}));
}

TEST(FalconCli, UnreachableAndNonConvergingInputsAreBadInput) {
  const Result ik = RunCli("falcon ik --position 0,0,0.3 --json");
  EXPECT_EQ(ik.code, 3);
  EXPECT_FALSE(ik.json()["reachable"].get<bool>());
  const Result fk = RunCli("falcon fk --encoders 30000,30000,30000 --json");
  EXPECT_EQ(fk.code, 3);
  EXPECT_FALSE(fk.json()["converged"].get<bool>());
  EXPECT_NE(fk.err.find("did not converge"), std::string::npos) << fk.err;
  EXPECT_EQ(RunCli("falcon fk --encoders 1,2,99999").code, 3);
  EXPECT_EQ(RunCli("falcon torque --position 0,0,0.5 --force 1,0,0").code, 3);
}

TEST(FalconCli, ProbeReportsTheBus) {
  const Result r = RunCli("falcon probe --json");
  // 0 when USB could be searched (no Falcon here), 1 when this machine has no USB access
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.code << r.err;
  const auto j = r.json();
  ExpectKeys(j, {"usb_available", "error", "falcons", "next_steps", "vendor_id", "product_id"});
  EXPECT_EQ(j["usb_available"].get<bool>(), r.code == 0);
  EXPECT_FALSE(j["next_steps"].empty());
  const Result human = RunCli("falcon probe");
  EXPECT_NE(human.out.find("next:"), std::string::npos) << human.out;
}

TEST(FalconCli, SimulatedBringupPasses) {
  const Result r = RunCli("falcon bringup --simulate --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = r.json();
  ExpectKeys(j, {"ok", "simulated", "stopped_at", "advice", "steps"});
  EXPECT_TRUE(j["ok"].get<bool>());
  std::vector<std::string> names;
  for (const auto& s : j["steps"]) {
    ExpectKeys(s, {"name", "status", "detail", "figures"});
    names.push_back(s["name"]);
  }
  EXPECT_EQ(names.front(), "open");
  EXPECT_EQ(names.back(), "close");
  EXPECT_EQ(names.size(), 11u);
  // progress went to stderr, so stdout is one JSON object
  EXPECT_NE(r.err.find("pull the grip all the way out"), std::string::npos);
}

TEST(FalconCli, SimulatedBringupUploadsAUserSuppliedFirmware) {
  const auto fw = std::filesystem::temp_directory_path() / ("hst_cli_fw_" + std::to_string(::getpid()) + ".bin");
  std::ofstream(fw, std::ios::binary) << std::string(500, 'Z');
  const Result r = RunCli("falcon bringup --simulate --simulate-fault flaky-firmware --firmware " + fw.string() + " --json");
  std::filesystem::remove(fw);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.json()["steps"][0]["detail"].get<std::string>().find("attempt 2"), std::string::npos);

  const Result missing = RunCli("falcon bringup --simulate --firmware /nonexistent/fw.bin --json");
  EXPECT_EQ(missing.code, 1);
  EXPECT_EQ(missing.json()["stopped_at"], "open");
  EXPECT_NE(missing.json()["steps"][0]["detail"].get<std::string>().find("/nonexistent/fw.bin"), std::string::npos);
}

TEST(FalconCli, SimulatedBringupStopsAtTheFirstProblem) {
  const Result homing = RunCli("falcon bringup --simulate --simulate-fault no-homing --homing-timeout 0.2 --json");
  EXPECT_EQ(homing.code, 1);
  EXPECT_EQ(homing.json()["stopped_at"], "homing");
  EXPECT_NE(homing.err.find("bring-up stopped at 'homing'"), std::string::npos) << homing.err;

  const Result unplug = RunCli("falcon bringup --simulate --simulate-fault unplug --json");
  EXPECT_EQ(unplug.code, 1);
  EXPECT_EQ(unplug.json()["stopped_at"], "force_+x");

  const Result reversed = RunCli("falcon bringup --simulate --simulate-fault reversed-motors");
  EXPECT_EQ(reversed.code, 1);
  EXPECT_NE(reversed.out.find("the other way"), std::string::npos) << reversed.out;

  EXPECT_EQ(RunCli("falcon bringup --simulate-fault unplug").code, 2);  // needs --simulate
  EXPECT_EQ(RunCli("falcon bringup --simulate --simulate-fault lightning").code, 2);
}

TEST(FalconCli, EverySubcommandHasHelp) {
  for (const char* sub : {"encode", "decode", "ik", "fk", "torque", "probe", "bringup"}) {
    const Result r = RunCli(std::string("falcon ") + sub + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("--json"), std::string::npos) << sub;
  }
}

}  // namespace
