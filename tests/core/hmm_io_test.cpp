#include "core/hmm_io.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/error.h"

namespace hst::core {
namespace {

using Json = nlohmann::json;

HmmSkillModel TwoStates() {
  HmmSkillModel m;
  m.features = {"t", "x"};
  m.hmm.states.weights = Eigen::Vector2d(0.4, 0.6);
  m.hmm.states.means = (Eigen::MatrixXd(2, 2) << 0.1, 1.0 / 3.0, 0.9, -2.0).finished();
  m.hmm.states.covariances = {(Eigen::MatrixXd(2, 2) << 0.01, 0.002, 0.002, 0.3).finished(),
                              (Eigen::MatrixXd(2, 2) << 0.02, 0.0, 0.0, 1e-5).finished()};
  m.hmm.transition = (Eigen::MatrixXd(2, 2) << 1.0 - 1.0 / 7.0, 1.0 / 7.0, 0.0, 1.0).finished();
  m.hmm.initial = Eigen::Vector2d(1.0, 0.0);
  m.preprocessing.resample = 100;
  m.training = HmmTrainingRecord{-12.5, -0.125, 9, true, 0.01, 100, 1, 1e-6, 1e-6, 50};
  m.input_range = InputRange{0.0, 1.0};
  return m;
}

TEST(HmmIo, RoundTripIsBitIdentical) {
  const HmmSkillModel m = TwoStates();
  const HmmSkillModel back = ParseHmmSkillModel(HmmSkillModelToJson(m), "h.json");
  EXPECT_EQ(back.features, m.features);
  EXPECT_EQ(back.hmm.transition, m.hmm.transition);
  EXPECT_EQ(back.hmm.initial, m.hmm.initial);
  EXPECT_EQ(back.hmm.states.means, m.hmm.states.means);
  EXPECT_EQ(back.hmm.states.weights, m.hmm.states.weights);
  for (int k = 0; k < 2; ++k) EXPECT_EQ(back.hmm.states.covariances[k], m.hmm.states.covariances[k]);
  EXPECT_EQ(back.topology, "left-right");
  EXPECT_EQ(back.preprocessing.resample, 100);
  ASSERT_TRUE(back.training && back.input_range);
  EXPECT_EQ(back.training->iterations, 9);
  EXPECT_EQ(HmmSkillModelToJson(back), HmmSkillModelToJson(m));
}

TEST(HmmIo, MinimalFileWithoutWeightsLoads) {
  Json j = Json::parse(HmmSkillModelToJson(TwoStates()));
  for (const char* key : {"weights", "K", "D", "schema_version", "preprocessing", "training", "input_range", "topology", "max_jump"})
    j.erase(key);
  const HmmSkillModel m = ParseHmmSkillModel(j.dump(), "h.json");
  EXPECT_EQ(m.K(), 2);
  EXPECT_DOUBLE_EQ(m.hmm.states.weights(1), 0.5);
}

struct BadHmm {
  const char* name;
  std::function<void(Json&)> change;
  const char* message;
};

class HmmBadInput : public ::testing::TestWithParam<BadHmm> {};

TEST_P(HmmBadInput, NamesFileAndJsonPath) {
  Json doc = Json::parse(HmmSkillModelToJson(TwoStates()));
  GetParam().change(doc);
  try {
    ParseHmmSkillModel(doc.dump(), "h.json");
    FAIL() << GetParam().name;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("h.json: ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find(GetParam().message), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryError, HmmBadInput,
    ::testing::Values(
        BadHmm{"gmm_file", [](Json& j) { j["kind"] = "gmm"; }, "kind: this is a GMM model file"},
        BadHmm{"no_transition", [](Json& j) { j.erase("transition"); }, "missing key 'transition'"},
        BadHmm{"transition_shape", [](Json& j) { j["transition"][1] = {1.0}; }, "transition[1]: expected 2 numbers"},
        BadHmm{"transition_sum", [](Json& j) { j["transition"][0] = {0.5, 0.4}; }, "transition[0]: sums to 0.9"},
        BadHmm{"negative", [](Json& j) { j["transition"][1] = {-0.5, 1.5}; }, "transition[1][0]: negative probability"},
        BadHmm{"initial_sum", [](Json& j) { j["initial"] = {0.5, 0.0}; }, "initial: sums to 0.5"},
        BadHmm{"initial_size", [](Json& j) { j["initial"] = {1.0}; }, "initial: expected 2 numbers, found 1"},
        BadHmm{"topology", [](Json& j) { j["topology"] = "circular"; }, "topology: must be"},
        BadHmm{"covariance", [](Json& j) { j["covariances"][1] = {{-1.0, 0.0}, {0.0, 1.0}}; }, "covariances[1]: not positive-definite"}),
    [](const ::testing::TestParamInfo<BadHmm>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace hst::core
