// PRIVATE to hst_core's .cpp files: the parts of model_io.cpp that the HMM file reader shares
// (schema version and kind, the mixture arrays, preprocessing, training statistics).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/gaussian_mixture.h"
#include "core/json_detail.h"
#include "core/model_io.h"
#include "core/skill_model.h"

namespace hst::core::detail {

constexpr int kSchemaVersion = 1;

// schema_version (not newer than kSchemaVersion) and kind (absent = "gmm") must match `kind`
void ReadKind(const JsonReader& r, const Json& doc, const std::string& kind);
// features, weights (uniform when absent and not required), means and covariances, validated
void ReadMixture(const JsonReader& r, const Json& doc, const ModelLimits& limits, bool weights_required,
                 std::vector<std::string>* features, GaussianMixture* gmm);
std::optional<InputRange> ReadInputRange(const JsonReader& r, const Json& doc);
// finite, non-negative, summing to 1 within tolerance
void CheckDistribution(const JsonReader& r, const Eigen::VectorXd& p, const std::string& path, double tolerance);
PreprocessOptions ReadPreprocessing(const JsonReader& r, const Json& j, std::string* alignment);
TrainingRecord ReadTraining(const JsonReader& r, const Json& j);

}  // namespace hst::core::detail
