// Model files (JSON) and GMR output (CSV).
//
// Model JSON (schema_version 1; README "Learning from demonstrations" documents every key):
//   {"schema_version": 1, "kind": "gmm", "features": ["t", "x", "y", "z"], "K": 5, "D": 4,
//    "weights": [K], "means": [K][D], "covariances": [K][D][D],
//    "preprocessing": {"resample": 40, "smooth": 4, "time": "step", "align": "none"},
//    "selection": {...}, "training": {...}, "input_range": [min, max],
//    "expected_loglik_mean": ..., "expected_duration": ..., "duration_sd": ...}
// Only features, weights, means and covariances are required (a file another tool wrote); K and
// D, when present, must agree with the arrays. Doubles are written in their shortest exact form,
// so a saved model reloads bit-identical. Loading validates everything and throws InputError
// naming the file and the JSON path of what is wrong (e.g. "covariances[2]: not positive-definite").
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "core/gaussian_mixture.h"
#include "core/skill_model.h"

namespace hst::core {

// clang-format off
struct ModelLimits {
  int max_components = 10000;            // K
  int max_dimensions = 512;              // D
  long max_numbers = 2'000'000;          // K * D * D (a 3-D skill with K = 20 has 320)
  std::size_t max_file_bytes = 32u << 20;  // checked before reading: the parsed tree takes ~10x the text
  double weight_sum_tolerance = 1e-6;    // |sum of weights - 1|
  double symmetry_tolerance = 1e-9;      // |S_ij - S_ji| relative to the largest |S_ij|
};
// clang-format on

// JSON text of a model
std::string SkillModelToJson(const SkillModel& model);
// parse and validate; `source_name` is used in messages
SkillModel ParseSkillModel(std::string_view json_text, const std::string& source_name, const ModelLimits& limits = {});
// atomic write
void SaveSkillModel(const std::string& path, const SkillModel& model);
// read and validate
SkillModel LoadSkillModel(const std::string& path, const ModelLimits& limits = {});

// the checks LoadSkillModel makes on the mixture itself (shapes, finite, weights summing to 1,
// symmetric positive-definite covariances); throws InputError naming `source_name` and the path
void ValidateMixture(const GaussianMixture& gmm, const std::string& source_name, const ModelLimits& limits = {});

// header of a GMR table: input, mean_<c> for each output, cov_<a>_<b> for a <= b
std::vector<std::string> GmrCsvHeader(const std::string& input_name, const std::vector<std::string>& outputs);
// write a GMR table (atomic): one row per query input with the conditional mean and covariance
//   inputs (T), means (T x O), covariances (T of O x O)
void WriteGmrCsv(const std::string& path, const std::string& input_name, const std::vector<std::string>& outputs,
                 const Eigen::VectorXd& inputs, const Eigen::MatrixXd& means,
                 const std::vector<Eigen::MatrixXd>& covariances);

}  // namespace hst::core
