#include "core/model_io.h"

#include <cmath>
#include <set>

#include "core/atomic_file.h"
#include "core/csv_io.h"
#include "core/error.h"
#include "core/gaussian.h"
#include "core/json_detail.h"
#include "core/model_json_detail.h"

namespace hst::core {

using detail::At;
using detail::Json;
using detail::JsonReader;
using detail::ToJson;
using detail::kSchemaVersion;

namespace {

//---------------- writing ----------------

Json SelectionToJson(const SelectionRecord& s) {
  Json j = {{"method", s.method}, {"K", s.K}, {"seconds", s.seconds}, {"kmax", s.kmax}, {"lambda", s.lambda}};
  Json table = Json::array();
  for (const SelectionRow& r : s.table)
    table.push_back(
        {{"K", r.K}, {"loglik", r.loglik}, {"aic", r.aic}, {"bic", r.bic}, {"caic", r.caic}, {"bic_lambda", r.bic_lambda}});
  j["table"] = table;
  j["chosen"] = Json::object();
  for (const auto& [criterion, k] : s.chosen) j["chosen"][criterion] = k;
  j["direction_counts"] = s.direction_counts;
  if (!s.reason.empty()) j["reason"] = s.reason;
  return j;
}

Json TrainingToJson(const TrainingRecord& t) {
  return {{"loglik", t.loglik},       {"loglik_mean", t.loglik_mean}, {"bic", t.bic},   {"iterations", t.iterations},
          {"converged", t.converged}, {"seconds", t.seconds},         {"n", t.n},       {"demos", t.demos},
          {"init", t.init},           {"tol", t.tol},                 {"reg", t.reg},   {"max_iter", t.max_iter},
          {"seed", t.seed}};
}

}  // namespace

//---------------- reading ----------------

namespace detail {

PreprocessOptions ReadPreprocessing(const JsonReader& r, const Json& j, std::string* alignment) {
  const std::string path = "preprocessing";
  r.Object(j, path);
  PreprocessOptions p;
  if (const Json* v = r.Optional(j, "resample")) p.resample = static_cast<int>(r.Integer(*v, At(path, "resample"), 0, 10'000'000));
  if (p.resample == 1) r.Fail(At(path, "resample"), "must be 0 (off) or at least 2");
  if (const Json* v = r.Optional(j, "smooth")) p.smooth = static_cast<int>(r.Integer(*v, At(path, "smooth"), 0, 10'000'000));
  if (const Json* v = r.Optional(j, "time")) {
    const std::string name = r.String(*v, At(path, "time"));
    try {
      p.time = ParseTimeNormalisation(name);
    } catch (const InputError& e) {
      r.Fail(At(path, "time"), e.what());
    }
  }
  if (const Json* v = r.Optional(j, "align")) {
    *alignment = r.String(*v, At(path, "align"));
    if (*alignment != "none" && *alignment != "dtw") r.Fail(At(path, "align"), "must be \"none\" or \"dtw\"");
  }
  return p;
}

}  // namespace detail

namespace {

SelectionRecord ReadSelection(const JsonReader& r, const Json& j) {
  const std::string path = "selection";
  r.Object(j, path);
  SelectionRecord s;
  if (const Json* v = r.Optional(j, "method")) s.method = r.String(*v, At(path, "method"));
  if (const Json* v = r.Optional(j, "K")) s.K = static_cast<int>(r.Integer(*v, At(path, "K"), 0, 1'000'000));
  if (const Json* v = r.Optional(j, "seconds")) s.seconds = r.Number(*v, At(path, "seconds"));
  if (const Json* v = r.Optional(j, "kmax")) s.kmax = static_cast<int>(r.Integer(*v, At(path, "kmax"), 0, 1'000'000));
  if (const Json* v = r.Optional(j, "lambda")) s.lambda = r.Number(*v, At(path, "lambda"));
  if (const Json* v = r.Optional(j, "table")) {
    const std::string tpath = At(path, "table");
    r.Array(*v, tpath);
    for (std::size_t i = 0; i < v->size(); ++i) {
      const std::string rp = At(tpath, static_cast<long>(i));
      const Json& row = r.Object((*v)[i], rp);
      SelectionRow out;
      out.K = static_cast<int>(r.Integer(r.Member(row, "K", rp), At(rp, "K"), 1, 1'000'000));
      out.loglik = r.Number(r.Member(row, "loglik", rp), At(rp, "loglik"));
      out.aic = r.Number(r.Member(row, "aic", rp), At(rp, "aic"));
      out.bic = r.Number(r.Member(row, "bic", rp), At(rp, "bic"));
      out.caic = r.Number(r.Member(row, "caic", rp), At(rp, "caic"));
      out.bic_lambda = r.Number(r.Member(row, "bic_lambda", rp), At(rp, "bic_lambda"));
      s.table.push_back(out);
    }
  }
  if (const Json* v = r.Optional(j, "chosen")) {
    const std::string cpath = At(path, "chosen");
    r.Object(*v, cpath);
    for (auto it = v->begin(); it != v->end(); ++it)
      s.chosen[it.key()] = static_cast<int>(r.Integer(it.value(), At(cpath, it.key().c_str()), 0, 1'000'000));
  }
  if (const Json* v = r.Optional(j, "direction_counts")) {
    const std::string dpath = At(path, "direction_counts");
    r.Array(*v, dpath);
    for (std::size_t i = 0; i < v->size(); ++i)
      s.direction_counts.push_back(static_cast<int>(r.Integer((*v)[i], At(dpath, static_cast<long>(i)), 0, 1'000'000'000)));
  }
  if (const Json* v = r.Optional(j, "reason")) s.reason = r.String(*v, At(path, "reason"));
  return s;
}

}  // namespace

namespace detail {

TrainingRecord ReadTraining(const JsonReader& r, const Json& j) {
  const std::string path = "training";
  r.Object(j, path);
  TrainingRecord t;
  const auto number = [&](const char* key, double* out) {
    if (const Json* v = r.Optional(j, key)) *out = r.Number(*v, At(path, key));
  };
  const auto integer = [&](const char* key, int* out) {
    if (const Json* v = r.Optional(j, key)) *out = static_cast<int>(r.Integer(*v, At(path, key), 0, 2'000'000'000));
  };
  number("loglik", &t.loglik);
  number("loglik_mean", &t.loglik_mean);
  number("bic", &t.bic);
  integer("iterations", &t.iterations);
  if (const Json* v = r.Optional(j, "converged")) t.converged = r.Boolean(*v, At(path, "converged"));
  number("seconds", &t.seconds);
  integer("n", &t.n);
  integer("demos", &t.demos);
  if (const Json* v = r.Optional(j, "init")) t.init = r.String(*v, At(path, "init"));
  number("tol", &t.tol);
  number("reg", &t.reg);
  integer("max_iter", &t.max_iter);
  if (const Json* v = r.Optional(j, "seed")) {
    if (!v->is_number_unsigned() && !(v->is_number_integer() && v->get<long long>() >= 0))
      r.Fail(At(path, "seed"), "expected a whole number >= 0");
    t.seed = v->get<unsigned long long>();
  }
  return t;
}

}  // namespace detail

//---------------- mixture validation ----------------

void ValidateMixture(const GaussianMixture& gmm, const std::string& source_name, const ModelLimits& limits) {
  const JsonReader r{source_name};
  const int K = gmm.K(), D = gmm.D();
  if (K < 1) r.Fail("weights", "a model needs at least one component");
  if (D < 1) r.Fail("means", "a model needs at least one dimension");
  if (gmm.means.rows() != K) r.Fail("means", "expected " + std::to_string(K) + " rows (one per weight)");
  if (static_cast<int>(gmm.covariances.size()) != K)
    r.Fail("covariances", "expected " + std::to_string(K) + " matrices (one per weight)");

  // weights: finite, non-negative, summing to 1
  double sum = 0.0;
  for (int k = 0; k < K; ++k) {
    const double w = gmm.weights(k);
    if (!std::isfinite(w)) r.Fail(At("weights", k), "not a finite number");
    if (w < 0.0) r.Fail(At("weights", k), "negative weight " + FormatNumber(w));
    sum += w;
  }
  if (std::abs(sum - 1.0) > limits.weight_sum_tolerance)
    r.Fail("weights", "sum to " + FormatNumber(sum) + " (must be 1 within " + FormatNumber(limits.weight_sum_tolerance) + ")");
  for (int k = 0; k < K; ++k)
    for (int d = 0; d < D; ++d)
      if (!std::isfinite(gmm.means(k, d))) r.Fail(At(At("means", k), d), "not a finite number");

  // covariances: D x D, finite, symmetric, positive-definite
  for (int k = 0; k < K; ++k) {
    const std::string path = At("covariances", k);
    const Eigen::MatrixXd& S = gmm.covariances[k];
    if (S.rows() != D || S.cols() != D)
      r.Fail(path, "expected " + std::to_string(D) + " x " + std::to_string(D) + ", found " + std::to_string(S.rows()) +
                       " x " + std::to_string(S.cols()));
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b)
        if (!std::isfinite(S(a, b))) r.Fail(At(At(path, a), b), "not a finite number");
    const double scale = S.cwiseAbs().maxCoeff();
    for (int a = 0; a < D; ++a)
      for (int b = a + 1; b < D; ++b)
        if (std::abs(S(a, b) - S(b, a)) > limits.symmetry_tolerance * scale)
          r.Fail(path, "not symmetric: [" + std::to_string(a) + "][" + std::to_string(b) + "] = " + FormatNumber(S(a, b)) +
                           " but [" + std::to_string(b) + "][" + std::to_string(a) + "] = " + FormatNumber(S(b, a)));
    GaussianDensity density;
    if (!density.Set(gmm.means.row(k).transpose(), S)) r.Fail(path, "not positive-definite");
  }
}

//---------------- model files ----------------

std::string SkillModelToJson(const SkillModel& model) {
  Json doc = Json::object();
  doc["schema_version"] = kSchemaVersion;
  doc["kind"] = "gmm";
  doc["features"] = model.features;
  doc["K"] = model.K();
  doc["D"] = model.D();
  doc["weights"] = ToJson(model.gmm.weights);
  doc["means"] = ToJson(model.gmm.means);
  Json covariances = Json::array();
  for (const Eigen::MatrixXd& S : model.gmm.covariances) covariances.push_back(ToJson(S));
  doc["covariances"] = covariances;
  doc["preprocessing"] = {{"resample", model.preprocessing.resample},
                          {"smooth", model.preprocessing.smooth},
                          {"time", TimeNormalisationName(model.preprocessing.time)},
                          {"align", model.alignment}};
  if (model.selection) doc["selection"] = SelectionToJson(*model.selection);
  if (model.training) doc["training"] = TrainingToJson(*model.training);
  if (model.input_range) doc["input_range"] = {model.input_range->min, model.input_range->max};
  if (model.expected_loglik_mean) doc["expected_loglik_mean"] = *model.expected_loglik_mean;
  if (model.expected_duration) doc["expected_duration"] = *model.expected_duration;
  if (model.duration_sd) doc["duration_sd"] = *model.duration_sd;
  // nlohmann writes doubles in their shortest form that reads back to the same bits
  return doc.dump(1) + "\n";
}

namespace detail {

// schema_version and kind; `kind` is what the caller reads ("gmm" or "hmm")
void ReadKind(const JsonReader& r, const Json& doc, const std::string& kind) {
  r.Object(doc, "");
  if (const Json* v = r.Optional(doc, "schema_version")) {
    const long version = r.Integer(*v, "schema_version", 1, 1'000'000);
    if (version > kSchemaVersion)
      r.Fail("schema_version", "written by a newer program (version " + std::to_string(version) + "; this one reads " +
                                   std::to_string(kSchemaVersion) + ")");
  }
  const Json* v = r.Optional(doc, "kind");
  const std::string found = v ? r.String(*v, "kind") : std::string("gmm");
  if (found == kind) return;
  if (found == "hmm") r.Fail("kind", "this is an HMM file (from `hmm`); use it with `gmra`");
  if (found == "gmm") r.Fail("kind", "this is a GMM model file (from `fit`), not an HMM");
  r.Fail("kind", "unknown model kind '" + found + "' (expected \"" + kind + "\")");
}

// features, then weights (optional: uniform when absent), means and covariances, validated
void ReadMixture(const JsonReader& r, const Json& doc, const ModelLimits& limits, bool weights_required,
                 std::vector<std::string>* features, GaussianMixture* gmm) {
  *features = r.Strings(r.Member(doc, "features", ""), "features");
  const long D = static_cast<long>(features->size());
  if (D < 2) r.Fail("features", "a model needs an input and at least one output feature");
  if (D > limits.max_dimensions)
    r.Fail("features", std::to_string(D) + " features exceed the limit of " + std::to_string(limits.max_dimensions));
  std::set<std::string> unique;
  for (long i = 0; i < D; ++i) {
    if ((*features)[i].empty()) r.Fail(At("features", i), "empty feature name");
    if (!unique.insert((*features)[i]).second) r.Fail(At("features", i), "duplicate feature '" + (*features)[i] + "'");
  }

  // shapes first: K from the weights (or the means), checked against K and D when given
  const Json* weights = weights_required ? &r.Member(doc, "weights", "") : r.Optional(doc, "weights");
  const Json& means = r.Array(r.Member(doc, "means", ""), "means");
  const long K = weights ? static_cast<long>(r.Array(*weights, "weights").size()) : static_cast<long>(means.size());
  const char* count_of = weights ? "weights" : "means";
  if (K < 1) r.Fail(count_of, "a model needs at least one component");
  if (K > limits.max_components)
    r.Fail(count_of, std::to_string(K) + " components exceed the limit of " + std::to_string(limits.max_components));
  if (K * D * D > limits.max_numbers)
    r.Fail("covariances", "the model is larger than the limit of " + std::to_string(limits.max_numbers) + " numbers");
  if (const Json* v = r.Optional(doc, "K"))
    if (r.Integer(*v, "K", 1, limits.max_components) != K)
      r.Fail("K", "is " + v->dump() + " but there are " + std::to_string(K) + " " + count_of);
  if (const Json* v = r.Optional(doc, "D"))
    if (r.Integer(*v, "D", 1, limits.max_dimensions) != D)
      r.Fail("D", "is " + v->dump() + " but there are " + std::to_string(D) + " features");

  gmm->weights = weights ? r.Vector(*weights, "weights", K) : Eigen::VectorXd::Constant(K, 1.0 / static_cast<double>(K));
  gmm->means = r.Matrix(means, "means", K, D);
  const Json& covariances = r.Array(r.Member(doc, "covariances", ""), "covariances");
  if (static_cast<long>(covariances.size()) != K)
    r.Fail("covariances", "expected " + std::to_string(K) + " matrices (one per " + (weights ? "weight" : "mean") +
                              "), found " + std::to_string(covariances.size()));
  gmm->covariances.clear();
  for (long k = 0; k < K; ++k) gmm->covariances.push_back(r.Matrix(covariances[k], At("covariances", k), D, D));
  ValidateMixture(*gmm, r.file, limits);
}

std::optional<InputRange> ReadInputRange(const JsonReader& r, const Json& doc) {
  const Json* v = r.Optional(doc, "input_range");
  if (!v) return std::nullopt;
  const Eigen::VectorXd range = r.Vector(*v, "input_range", 2);
  if (!(range(0) < range(1))) r.Fail("input_range", "the first value must be below the second");
  return InputRange{range(0), range(1)};
}

// a probability vector: finite, non-negative, summing to 1
void CheckDistribution(const JsonReader& r, const Eigen::VectorXd& p, const std::string& path, double tolerance) {
  for (Eigen::Index i = 0; i < p.size(); ++i)
    if (p(i) < 0.0) r.Fail(At(path, static_cast<long>(i)), "negative probability " + FormatNumber(p(i)));
  if (std::abs(p.sum() - 1.0) > tolerance)
    r.Fail(path, "sums to " + FormatNumber(p.sum()) + " (must be 1 within " + FormatNumber(tolerance) + ")");
}

}  // namespace detail

using detail::ReadInputRange;
using detail::ReadKind;
using detail::ReadMixture;
using detail::ReadPreprocessing;
using detail::ReadTraining;

SkillModel ParseSkillModel(std::string_view json_text, const std::string& source_name, const ModelLimits& limits) {
  const JsonReader r{source_name};
  const Json doc = r.Parse(json_text);
  ReadKind(r, doc, "gmm");
  SkillModel model;
  ReadMixture(r, doc, limits, true, &model.features, &model.gmm);

  // the optional parts
  if (const Json* v = r.Optional(doc, "preprocessing")) model.preprocessing = ReadPreprocessing(r, *v, &model.alignment);
  if (const Json* v = r.Optional(doc, "selection")) model.selection = ReadSelection(r, *v);
  if (const Json* v = r.Optional(doc, "training")) model.training = ReadTraining(r, *v);
  model.input_range = ReadInputRange(r, doc);
  if (const Json* v = r.Optional(doc, "expected_loglik_mean")) model.expected_loglik_mean = r.Number(*v, "expected_loglik_mean");
  if (const Json* v = r.Optional(doc, "expected_duration")) model.expected_duration = r.Number(*v, "expected_duration");
  if (const Json* v = r.Optional(doc, "duration_sd")) model.duration_sd = r.Number(*v, "duration_sd");
  return model;
}

void SaveSkillModel(const std::string& path, const SkillModel& model) {
  HST_ASSERT(static_cast<int>(model.features.size()) == model.D() && "one feature name per model dimension");
  WriteFileAtomic(path, SkillModelToJson(model));
}

SkillModel LoadSkillModel(const std::string& path, const ModelLimits& limits) {
  return ParseSkillModel(ReadFileLimited(path, limits.max_file_bytes), path, limits);
}

//---------------- GMR table ----------------

std::vector<std::string> GmrCsvHeader(const std::string& input_name, const std::vector<std::string>& outputs) {
  std::vector<std::string> names{input_name};
  for (const std::string& c : outputs) names.push_back("mean_" + c);
  for (std::size_t a = 0; a < outputs.size(); ++a)
    for (std::size_t b = a; b < outputs.size(); ++b) names.push_back("cov_" + outputs[a] + "_" + outputs[b]);
  return names;
}

void WriteGmrCsv(const std::string& path, const std::string& input_name, const std::vector<std::string>& outputs,
                 const Eigen::VectorXd& inputs, const Eigen::MatrixXd& means,
                 const std::vector<Eigen::MatrixXd>& covariances) {
  const int T = static_cast<int>(inputs.size());
  const int O = static_cast<int>(outputs.size());
  HST_ASSERT(means.rows() == T && means.cols() == O && static_cast<int>(covariances.size()) == T &&
             "one mean row and one covariance per query input");
  const std::vector<std::string> names = GmrCsvHeader(input_name, outputs);
  Eigen::MatrixXd rows(T, static_cast<Eigen::Index>(names.size()));
  for (int i = 0; i < T; ++i) {
    int c = 0;
    rows(i, c++) = inputs(i);
    for (int o = 0; o < O; ++o) rows(i, c++) = means(i, o);
    for (int a = 0; a < O; ++a)
      for (int b = a; b < O; ++b) rows(i, c++) = covariances[i](a, b);
  }
  WriteCsvTable(path, names, rows);
}

}  // namespace hst::core
