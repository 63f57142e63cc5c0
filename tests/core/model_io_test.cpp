#include "core/model_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>

#include "core/csv_io.h"
#include "core/error.h"

namespace hst::core {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// a model with awkward doubles (thirds, tiny and huge magnitudes) in every field
SkillModel Awkward() {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  SkillModel m;
  m.features = {"t", "x", "y"};
  const int K = 3, D = 3;
  m.gmm.weights = Eigen::Vector3d(1.0 / 3.0, 1.0 / 7.0, 1.0 - 1.0 / 3.0 - 1.0 / 7.0);
  m.gmm.means.resize(K, D);
  for (int k = 0; k < K; ++k)
    for (int d = 0; d < D; ++d) m.gmm.means(k, d) = normal(rng) * std::pow(10.0, d - 1);
  for (int k = 0; k < K; ++k) {
    Eigen::MatrixXd A(D, D);
    for (int i = 0; i < D * D; ++i) A(i) = normal(rng);
    Eigen::MatrixXd S = A * A.transpose() + 1e-3 * Eigen::MatrixXd::Identity(D, D);
    S = 0.5 * (S + S.transpose());
    m.gmm.covariances.push_back(S * 1e-4);
  }
  m.preprocessing = {.resample = 40, .smooth = 4, .time = TimeNormalisation::kStep};
  m.alignment = "dtw";
  SelectionRecord s;
  s.method = "auto";
  s.K = 3;
  s.seconds = 0.0123;
  s.kmax = 2;
  s.table = {{1, -10.5, 30.0, 35.1, 36.2, 21.0000001}, {2, -5.25, 1.0 / 3.0, 2e-17, 3e300, -0.1}};
  s.chosen = {{"bic", 2}, {"direction", 3}};
  s.direction_counts = {3, 3, 4};
  s.reason = "because";
  m.selection = s;
  TrainingRecord t;
  t.loglik = -123.456789012345678;
  t.loglik_mean = -0.1 / 3.0;
  t.bic = 1e-300;
  t.iterations = 17;
  t.converged = true;
  t.seconds = 0.001;
  t.n = 200;
  t.demos = 5;
  t.init = "tbins";
  t.tol = 0.0;
  t.reg = 1e-6;
  t.max_iter = 300;
  t.seed = 18446744073709551615ull;
  m.training = t;
  m.input_range = InputRange{1.0, 40.0};
  m.expected_loglik_mean = 2.0 / 3.0;
  m.expected_duration = 4.78;
  m.duration_sd = 0.3;
  return m;
}

TEST(ModelIo, RoundTripIsBitIdentical) {
  const SkillModel m = Awkward();
  const SkillModel back = ParseSkillModel(SkillModelToJson(m), "m.json");
  EXPECT_EQ(back.features, m.features);
  EXPECT_EQ(back.gmm.weights, m.gmm.weights);  // exact, not approximate
  EXPECT_EQ(back.gmm.means, m.gmm.means);
  for (int k = 0; k < m.K(); ++k) EXPECT_EQ(back.gmm.covariances[k], m.gmm.covariances[k]);
  EXPECT_EQ(back.preprocessing.resample, 40);
  EXPECT_EQ(back.preprocessing.smooth, 4);
  EXPECT_EQ(back.preprocessing.time, TimeNormalisation::kStep);
  EXPECT_EQ(back.alignment, "dtw");
  ASSERT_TRUE(back.selection && back.training && back.input_range);
  EXPECT_EQ(back.selection->method, "auto");
  ASSERT_EQ(back.selection->table.size(), 2u);
  EXPECT_EQ(back.selection->table[1].aic, 1.0 / 3.0);
  EXPECT_EQ(back.selection->table[1].caic, 3e300);
  EXPECT_EQ(back.selection->chosen, m.selection->chosen);
  EXPECT_EQ(back.selection->direction_counts, m.selection->direction_counts);
  EXPECT_EQ(back.selection->reason, "because");
  EXPECT_EQ(back.training->loglik, m.training->loglik);
  EXPECT_EQ(back.training->loglik_mean, m.training->loglik_mean);
  EXPECT_EQ(back.training->bic, 1e-300);
  EXPECT_EQ(back.training->iterations, 17);
  EXPECT_TRUE(back.training->converged);
  EXPECT_EQ(back.training->init, "tbins");
  EXPECT_EQ(back.training->seed, m.training->seed);
  EXPECT_EQ(back.input_range->max, 40.0);
  EXPECT_EQ(*back.expected_loglik_mean, 2.0 / 3.0);
  EXPECT_EQ(*back.expected_duration, 4.78);
  // and the text is stable: writing the reloaded model gives the same bytes
  EXPECT_EQ(SkillModelToJson(back), SkillModelToJson(m));
}

TEST(ModelIo, SavesAtomicallyAndLoadsFromDisk) {
  const fs::path dir = fs::temp_directory_path() / ("hst_model_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "m.json").string();
  SaveSkillModel(path, Awkward());
  const SkillModel back = LoadSkillModel(path);
  EXPECT_EQ(back.gmm.means, Awkward().gmm.means);
  fs::remove_all(dir);
}

TEST(ModelIo, MinimalFileFromAnotherToolLoads) {
  const std::string text = R"({
    "features": ["time", "x"],
    "weights": [0.25, 0.75],
    "means": [[0.0, 1.0], [1.0, -1.0]],
    "covariances": [[[1.0, 0.5], [0.5, 2.0]], [[0.1, 0.0], [0.0, 0.1]]]
  })";
  const SkillModel m = ParseSkillModel(text, "other.json");
  EXPECT_EQ(m.K(), 2);
  EXPECT_EQ(m.D(), 2);
  EXPECT_EQ(m.input_name(), "time");
  EXPECT_EQ(m.output_names(), (std::vector<std::string>{"x"}));
  EXPECT_FALSE(m.selection || m.training || m.input_range || m.expected_loglik_mean);
  EXPECT_EQ(m.preprocessing.resample, 0);
  EXPECT_EQ(m.alignment, "none");
  EXPECT_EQ(m.gmm.covariances[0](0, 1), 0.5);
}

struct BadModel {
  const char* name;
  std::function<void(Json&)> change;
  const char* message;
};

Json MinimalJson() {
  return Json::parse(R"({
    "features": ["t", "x"], "K": 2, "D": 2,
    "weights": [0.5, 0.5],
    "means": [[0.0, 1.0], [1.0, 2.0]],
    "covariances": [[[1.0, 0.0], [0.0, 1.0]], [[2.0, 0.1], [0.1, 1.0]]]
  })");
}

class ModelBadInput : public ::testing::TestWithParam<BadModel> {};

TEST_P(ModelBadInput, NamesFileAndJsonPath) {
  Json doc = MinimalJson();
  ASSERT_NO_THROW(ParseSkillModel(doc.dump(), "m.json"));
  GetParam().change(doc);
  try {
    ParseSkillModel(doc.dump(), "m.json");
    FAIL() << GetParam().name;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("m.json: ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find(GetParam().message), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryError, ModelBadInput,
    ::testing::Values(
        BadModel{"no_features", [](Json& j) { j.erase("features"); }, "missing key 'features'"},
        BadModel{"one_feature", [](Json& j) { j["features"] = {"t"}; }, "features: a model needs an input and at least one output"},
        BadModel{"duplicate_feature", [](Json& j) { j["features"] = {"t", "t"}; }, "features[1]: duplicate feature 't'"},
        BadModel{"feature_not_string", [](Json& j) { j["features"][1] = 3; }, "features[1]: expected a string"},
        BadModel{"no_weights", [](Json& j) { j.erase("weights"); }, "missing key 'weights'"},
        BadModel{"no_components", [](Json& j) { j["weights"] = Json::array(); }, "weights: a model needs at least one component"},
        BadModel{"weights_sum", [](Json& j) { j["weights"] = {0.5, 0.6}; }, "weights: sum to 1.1 (must be 1 within 1e-06)"},
        BadModel{"negative_weight", [](Json& j) { j["weights"] = {1.5, -0.5}; }, "weights[1]: negative weight -0.5"},
        BadModel{"null_weight", [](Json& j) { j["weights"][0] = nullptr; }, "weights[0]: expected a finite number, found null"},
        BadModel{"K_mismatch", [](Json& j) { j["K"] = 3; }, "K: is 3 but there are 2 weights"},
        BadModel{"D_mismatch", [](Json& j) { j["D"] = 3; }, "D: is 3 but there are 2 features"},
        BadModel{"means_rows", [](Json& j) { j["means"].erase(1); }, "means: expected 2 rows, found 1"},
        BadModel{"means_cols", [](Json& j) { j["means"][1] = {1.0}; }, "means[1]: expected 2 numbers, found 1"},
        BadModel{"mean_text", [](Json& j) { j["means"][1][0] = "1"; }, "means[1][0]: expected a number, found a string"},
        BadModel{"mean_huge", [](Json& j) { j["means"][0][0] = 1e308 * 10; }, "means[0][0]: expected a finite number"},
        BadModel{"covariance_count", [](Json& j) { j["covariances"].erase(0); }, "covariances: expected 2 matrices"},
        BadModel{"covariance_shape", [](Json& j) { j["covariances"][1][1] = {1.0}; }, "covariances[1][1]: expected 2 numbers"},
        BadModel{"not_symmetric", [](Json& j) { j["covariances"][1][0][1] = 0.2; }, "covariances[1]: not symmetric: [0][1] = 0.2 but [1][0] = 0.1"},
        BadModel{"not_positive_definite", [](Json& j) { j["covariances"][0] = {{1.0, 2.0}, {2.0, 1.0}}; }, "covariances[0]: not positive-definite"},
        BadModel{"zero_covariance", [](Json& j) { j["covariances"][0] = {{0.0, 0.0}, {0.0, 0.0}}; }, "covariances[0]: not positive-definite"},
        BadModel{"newer_schema", [](Json& j) { j["schema_version"] = 2; }, "schema_version: written by a newer program"},
        BadModel{"hmm_kind", [](Json& j) { j["kind"] = "hmm"; }, "kind: this is an HMM file"},
        BadModel{"bad_time", [](Json& j) { j["preprocessing"] = {{"time", "seconds"}}; }, "preprocessing.time: unknown time normalisation 'seconds'"},
        BadModel{"bad_range", [](Json& j) { j["input_range"] = {2.0, 1.0}; }, "input_range: the first value must be below the second"},
        BadModel{"bad_table_row", [](Json& j) { j["selection"] = {{"table", {{{"K", 1}}}}}; }, "selection.table[0]: missing key 'loglik'"},
        BadModel{"bad_iterations", [](Json& j) { j["training"] = {{"iterations", 1.5}}; }, "training.iterations: expected a whole number"},
        BadModel{"not_object", [](Json& j) { j = Json::array(); }, "expected an object, found an array"}),
    [](const ::testing::TestParamInfo<BadModel>& info) { return std::string(info.param.name); });

TEST(ModelIo, SyntaxErrorsNameLineAndColumn) {
  try {
    ParseSkillModel("{\n  \"features\": [\"t\", \"x\"],\n  \"weights\": [1.0,]\n}", "m.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_GT(e.column(), 1) << e.what();
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseSkillModel("", "m.json"), InputError);
  EXPECT_THROW(ParseSkillModel(std::string("\x00\x01\x02", 3), "m.json"), InputError);
}

TEST(ModelIo, SizeLimitsAreEnforcedBeforeReadingTheArrays) {
  Json doc = MinimalJson();
  ModelLimits tight;
  tight.max_components = 1;
  EXPECT_THROW(ParseSkillModel(doc.dump(), "m.json", tight), InputError);
  tight = ModelLimits{};
  tight.max_numbers = 7;
  EXPECT_THROW(ParseSkillModel(doc.dump(), "m.json", tight), InputError);
}

TEST(GmrCsv, HeaderAndRowsFollowTheIssueLayout) {
  EXPECT_EQ(GmrCsvHeader("t", {"x", "y"}),
            (std::vector<std::string>{"t", "mean_x", "mean_y", "cov_x_x", "cov_x_y", "cov_y_y"}));
  const fs::path dir = fs::temp_directory_path() / ("hst_gmr_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "g.csv").string();
  const Eigen::Vector2d inputs(0.0, 1.0);
  const Eigen::MatrixXd means = (Eigen::MatrixXd(2, 2) << 1, 2, 3, 4).finished();
  const std::vector<Eigen::MatrixXd> covs = {(Eigen::MatrixXd(2, 2) << 0.1, 0.2, 0.2, 0.3).finished(),
                                             (Eigen::MatrixXd(2, 2) << 1.0 / 3.0, 0.0, 0.0, 5.0).finished()};
  WriteGmrCsv(path, "t", {"x", "y"}, inputs, means, covs);
  const DemoSet read = ReadDemoSet(path);
  ASSERT_EQ(read.channels.size(), 5u);
  EXPECT_EQ(read.demos[0].values(1, 0), 3.0);
  EXPECT_EQ(read.demos[0].values(1, 2), 1.0 / 3.0);  // cov_x_x, exact
  EXPECT_EQ(read.demos[0].values(0, 3), 0.2);        // cov_x_y
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hst::core
