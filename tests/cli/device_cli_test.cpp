// skilltrainer-cli devices | record | guide end to end: the scripted expert records through the
// simulated Falcon and the servo loop, a replay records the same movement again, and the PID
// guides the simulated Falcon (alone, or held by a scripted novice) along a model's GMR.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/csv_io.h"
#include "core/em.h"
#include "core/model_io.h"
#include "tests/cli/cli_runner.h"

namespace hst::cli_test {
namespace {

const std::string kGesture = "pull-left-right-forward";

class DeviceCli : public CliTest {
 protected:
  // a model of the bundled skill with time as recorded (t in s), fitted here
  std::string Model() const {
    core::CsvReadOptions read;
    read.channels = {"x", "y", "z"};
    const core::DemoSet set = core::ReadDemoSet(Skill(kGesture), read);
    core::EmOptions em;
    em.components = 7;
    em.init = core::EmInit::kTimeBins;
    em.reg = 1e-8;
    const core::EmResult fit = core::FitGaussianMixture(set.Stacked(), em);
    core::SkillModel model;
    model.features = {"t", "x", "y", "z"};
    model.gmm = fit.model;
    double duration = 0.0;
    for (const core::Demonstration& d : set.demos) duration += d.input[d.samples() - 1] / set.demo_count();
    model.input_range = core::InputRange{0.0, duration};
    model.expected_duration = duration;
    const std::string path = File("model.json");
    core::SaveSkillModel(path, model);
    return path;
  }
};

std::vector<std::vector<double>> Rows(const std::string& path, std::string* header) {
  std::ifstream in(path);
  std::getline(in, *header);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) row.push_back(std::stod(field));
    rows.push_back(row);
  }
  return rows;
}

TEST_F(DeviceCli, DevicesListsTheFalconSlotAndEverySimulatedString) {
  const CliRun run = Run({"devices", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::vector<std::string> specs;
  int falcons = 0;
  const auto j = run.Json();
  for (const auto& d : j["devices"]) {
    specs.push_back(d["device"]);
    if (d["kind"] == "falcon") ++falcons;
  }
  EXPECT_GE(falcons, 1);  // a Falcon found on USB, or the slot saying why none is usable
  const std::vector<std::string> wanted = {"sim", "sim:mouse", "sim:expert:" + kGesture, "sim:expert:lift-push-lower-return",
                                           "sim:novice:average", "sim:novice:shaky", "replay:<file>[#<demo>]"};
  for (const std::string& expected : wanted) {
    EXPECT_NE(std::find(specs.begin(), specs.end(), expected), specs.end()) << expected;
  }
  const CliRun human = Run({"devices"});
  ASSERT_EQ(human.exit_code, 0);
  EXPECT_NE(human.out.find("sim:expert:" + kGesture), std::string::npos) << human.out;
  EXPECT_NE(human.out.find("scripted expert performing the gesture '" + kGesture + "'"), std::string::npos) << human.out;
}

TEST_F(DeviceCli, RecordWritesOneStreamedFilePerDemoAndTheSet) {
  const CliRun run = Run({"record", "--device", "sim:expert:" + kGesture, "--demos", "2", "--seed", "5", "--out",
                          File("demos"), "--set", File("set.csv"), "--set-rate", "100", "--decimals", "6", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = run.Json();
  ASSERT_EQ(j["demos"].size(), 2u);
  EXPECT_EQ(j["loop"]["time"], "virtual");
  EXPECT_EQ(j["samples_dropped"], 0);
  for (int i = 0; i < 2; ++i) {
    const std::string file = File("demos/demo_0" + std::to_string(i + 1) + ".csv");
    EXPECT_EQ(j["demos"][i]["file"], file);
    std::string header;
    const auto rows = Rows(file, &header);
    EXPECT_EQ(header, "t,x,y,z,vx,vy,vz,fx,fy,fz,buttons");
    EXPECT_EQ(static_cast<int>(rows.size()), j["demos"][i]["samples"].get<int>());
    EXPECT_GT(j["demos"][i]["duration_s"].get<double>(), 2.0);
    EXPECT_NEAR(rows[1][0] - rows[0][0], 0.001, 1e-9);  // every 1 kHz tick
    for (const auto& r : rows) EXPECT_EQ(r[10], 4.0);  // the centre button held throughout
  }
  // the set: demo,t,x,y,z at 100 Hz, as the bundled skills
  const core::DemoSet set = core::ReadDemoSet(File("set.csv"));
  ASSERT_EQ(set.demo_count(), 2);
  EXPECT_EQ(set.channels, (std::vector<std::string>{"x", "y", "z"}));
  EXPECT_NEAR(set.demos[0].input[1] - set.demos[0].input[0], 0.01, 1e-9);
  EXPECT_NE(ReadWhole(File("set.csv")).find("demo,t,x,y,z\n1,0.000000,"), std::string::npos);
  // the demos differ as an expert's do, and the same seed gives the same bytes
  EXPECT_GT((set.demos[0].values.row(100) - set.demos[1].values.row(100)).norm(), 1e-4);
  ASSERT_EQ(Run({"record", "--device", "sim:expert:" + kGesture, "--demos", "2", "--seed", "5", "--out", File("again"),
                 "--set", File("again.csv"), "--decimals", "6"})
                .exit_code,
            0);
  EXPECT_EQ(ReadWhole(File("again.csv")), ReadWhole(File("set.csv")));
}

TEST_F(DeviceCli, AReplayRecordsTheSameMovementAgain) {
  ASSERT_EQ(Run({"record", "--device", "sim:expert:" + kGesture, "--demos", "1", "--out", File("a")}).exit_code, 0);
  const CliRun run = Run({"record", "--device", "replay:" + File("a/demo_01.csv"), "--demos", "1", "--out", File("b")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("recorded 1 demos from replay:"), std::string::npos) << run.out;
  std::string ha, hb;
  const auto a = Rows(File("a/demo_01.csv"), &ha), b = Rows(File("b/demo_01.csv"), &hb);
  ASSERT_NEAR(static_cast<double>(a.size()), static_cast<double>(b.size()), 1.0);
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    for (int c = 0; c <= 6; ++c) ASSERT_NEAR(a[i][c], b[i][c], 1e-9) << "row " << i << " column " << c;
  }
}

TEST_F(DeviceCli, RecordRefusesWhatCannotPerform) {
  const CliRun nobody = Run({"record", "--device", "sim", "--out", File("x")});
  EXPECT_EQ(nobody.exit_code, 3);
  EXPECT_NE(nobody.err.find("nobody performs on it by itself"), std::string::npos) << nobody.err;
  const CliRun gesture = Run({"record", "--device", "sim:expert:juggle", "--out", File("x")});
  EXPECT_EQ(gesture.exit_code, 3);
  EXPECT_NE(gesture.err.find("no gesture 'juggle'"), std::string::npos) << gesture.err;
  EXPECT_EQ(Run({"record", "--device", "sim:expert:" + kGesture, "--demos", "0", "--out", File("x")}).exit_code, 2);
  EXPECT_EQ(Run({"record", "--device", "sim:expert:" + kGesture}).exit_code, 2);  // no --out
  std::ofstream(File("one.csv")) << "t,x,y,z\n0,0,0,0\n1,0.01,0,0\n";
  const CliRun twice = Run({"record", "--device", "replay:" + File("one.csv"), "--demos", "2", "--out", File("x")});
  EXPECT_EQ(twice.exit_code, 3);
  EXPECT_NE(twice.err.find("a replay performs once"), std::string::npos) << twice.err;
}

TEST_F(DeviceCli, GuideTracksTheGmrWithinTheStatedErrorAndNeverExceedsTheCap) {
  const std::string model = Model();
  const CliRun run = Run({"guide", "--model", model, "--device", "sim", "--out", File("trial.csv"), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = run.Json();
  // stated figure (README): the free simulated Falcon follows the GMR within 0.3 mm RMS
  EXPECT_LT(j["tracking_rms_error_m"].get<double>(), 0.3e-3);
  EXPECT_GT(j["tracking_rms_error_m"].get<double>(), 0.0);
  EXPECT_LE(j["peak_force_N"].get<double>(), 4.0 + 1e-9);
  EXPECT_GT(j["peak_force_N"].get<double>(), 0.05);  // it really pushed
  EXPECT_EQ(j["force_limit_N"], 4.0);
  EXPECT_FALSE(j["gains_clamped"].get<bool>());
  ASSERT_TRUE(j["score"].is_object());
  // the trial follows the model: a small RMS distance to its GMR mean, and a duration near the demos'
  EXPECT_LT(j["score"]["rmse"].get<double>(), 2e-3);
  EXPECT_LT(std::abs(j["score"]["duration_error"].get<double>()), 0.05);
  // the trial CSV: the follow phase at 1 kHz with the force actually commanded
  std::string header;
  const auto rows = Rows(File("trial.csv"), &header);
  EXPECT_EQ(header, "t,x,y,z,vx,vy,vz,fx,fy,fz,buttons");
  EXPECT_NEAR(static_cast<double>(rows.size()), j["follow_ticks"].get<double>(), 2.0);
  double peak = 0.0;
  for (const auto& r : rows) peak = std::max(peak, std::sqrt(r[7] * r[7] + r[8] * r[8] + r[9] * r[9]));
  EXPECT_LE(peak, 4.0 + 1e-6);
  EXPECT_GT(peak, 0.0);

  const CliRun human = Run({"guide", "--model", model, "--device", "sim", "--out", File("trial2.csv")});
  ASSERT_EQ(human.exit_code, 0) << human.err;
  EXPECT_NE(human.out.find("tracking error: RMS "), std::string::npos) << human.out;
  EXPECT_NE(human.out.find("score: log-likelihood "), std::string::npos) << human.out;
  EXPECT_NE(human.out.find("loop: virtual time"), std::string::npos) << human.out;
}

TEST_F(DeviceCli, GuideMovesASimulatedNoviceUnderALowCap) {
  const std::string model = Model();
  const CliRun run = Run({"guide", "--model", model, "--device", "sim:novice:average", "--eyes", "closed", "--cap", "1.5",
                          "--out", File("trial.csv"), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = run.Json();
  EXPECT_LE(j["peak_force_N"].get<double>(), 1.5 + 1e-9);
  EXPECT_EQ(j["force_limit_N"], 1.5);
  // the hand yields to the guidance: the grip stays along the path
  EXPECT_GT(j["tracking_rms_error_m"].get<double>(), 0.0);
  EXPECT_LT(j["tracking_rms_error_m"].get<double>(), 10e-3);
}

TEST_F(DeviceCli, GuideRejectsBadModelsAndOptions) {
  const CliRun missing = Run({"guide", "--model", File("none.json"), "--device", "sim", "--out", File("t.csv")});
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_NE(missing.err.find("none.json"), std::string::npos) << missing.err;
  std::ofstream(File("m.json")) << R"({"features": ["t", "a"], "weights": [1], "means": [[0, 0]],
    "covariances": [[[1, 0], [0, 1]]]})";
  const CliRun no_xyz = Run({"guide", "--model", File("m.json"), "--device", "sim", "--out", File("t.csv")});
  EXPECT_EQ(no_xyz.exit_code, 3);
  EXPECT_NE(no_xyz.err.find("guidance needs a model with outputs x, y, z"), std::string::npos) << no_xyz.err;
  const std::string model = Model();
  EXPECT_EQ(Run({"guide", "--model", model, "--device", "sim", "--out", File("t.csv"), "--gains", "wild"}).exit_code, 2);
  EXPECT_EQ(Run({"guide", "--model", model, "--device", "phantom", "--out", File("t.csv")}).exit_code, 3);
}

}  // namespace
}  // namespace hst::cli_test
