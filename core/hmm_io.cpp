#include "core/hmm_io.h"

#include "core/atomic_file.h"
#include "core/csv_io.h"
#include "core/error.h"
#include "core/json_detail.h"
#include "core/model_json_detail.h"

namespace hst::core {

using detail::At;
using detail::Json;
using detail::JsonReader;
using detail::kSchemaVersion;
using detail::ToJson;
using detail::CheckDistribution;
using detail::ReadInputRange;
using detail::ReadKind;
using detail::ReadMixture;
using detail::ReadPreprocessing;
using detail::ReadTraining;

std::string HmmSkillModelToJson(const HmmSkillModel& model) {
  const HiddenMarkovModel& h = model.hmm;
  Json doc = Json::object();
  doc["schema_version"] = kSchemaVersion;
  doc["kind"] = "hmm";
  doc["features"] = model.features;
  doc["K"] = model.K();
  doc["D"] = model.D();
  doc["topology"] = model.topology;
  doc["max_jump"] = model.max_jump;
  doc["initial"] = ToJson(h.initial);
  doc["transition"] = ToJson(h.transition);
  doc["weights"] = ToJson(h.states.weights);
  doc["means"] = ToJson(h.states.means);
  Json covariances = Json::array();
  for (const Eigen::MatrixXd& S : h.states.covariances) covariances.push_back(ToJson(S));
  doc["covariances"] = covariances;
  doc["preprocessing"] = {{"resample", model.preprocessing.resample},
                          {"smooth", model.preprocessing.smooth},
                          {"time", TimeNormalisationName(model.preprocessing.time)}};
  if (model.training) {
    const HmmTrainingRecord& t = *model.training;
    doc["training"] = {{"loglik", t.loglik},   {"loglik_mean", t.loglik_mean}, {"iterations", t.iterations},
                       {"converged", t.converged}, {"seconds", t.seconds},     {"n", t.n},
                       {"demos", t.demos},     {"tol", t.tol},                 {"reg", t.reg},
                       {"max_iter", t.max_iter}};
  }
  if (model.input_range) doc["input_range"] = {model.input_range->min, model.input_range->max};
  return doc.dump(1) + "\n";
}

HmmSkillModel ParseHmmSkillModel(std::string_view json_text, const std::string& source_name, const ModelLimits& limits) {
  const JsonReader r{source_name};
  const Json doc = r.Parse(json_text);
  ReadKind(r, doc, "hmm");
  HmmSkillModel model;
  ReadMixture(r, doc, limits, false, &model.features, &model.hmm.states);
  const long K = model.hmm.states.K();

  // the chain: initial distribution and transition rows
  model.hmm.initial = r.Vector(r.Member(doc, "initial", ""), "initial", K);
  CheckDistribution(r, model.hmm.initial, "initial", limits.weight_sum_tolerance);
  model.hmm.transition = r.Matrix(r.Member(doc, "transition", ""), "transition", K, K);
  for (long i = 0; i < K; ++i)
    CheckDistribution(r, model.hmm.transition.row(i).transpose(), At("transition", i), limits.weight_sum_tolerance);
  if (const Json* v = r.Optional(doc, "topology")) {
    model.topology = r.String(*v, "topology");
    if (model.topology != "left-right" && model.topology != "ergodic")
      r.Fail("topology", "must be \"left-right\" or \"ergodic\"");
  }
  if (const Json* v = r.Optional(doc, "max_jump")) model.max_jump = static_cast<int>(r.Integer(*v, "max_jump", 1, K > 1 ? K - 1 : 1));
  try {
    ValidateHmm(model.hmm);
  } catch (const InputError& e) {
    r.Fail("", e.what());
  }

  if (const Json* v = r.Optional(doc, "preprocessing")) {
    std::string alignment;
    model.preprocessing = ReadPreprocessing(r, *v, &alignment);
  }
  if (const Json* v = r.Optional(doc, "training")) {
    const TrainingRecord t = ReadTraining(r, *v);
    model.training = HmmTrainingRecord{t.loglik, t.loglik_mean, t.iterations, t.converged, t.seconds,
                                       t.n,      t.demos,       t.tol,        t.reg,       t.max_iter};
  }
  model.input_range = ReadInputRange(r, doc);
  return model;
}

void SaveHmmSkillModel(const std::string& path, const HmmSkillModel& model) {
  HST_ASSERT(static_cast<int>(model.features.size()) == model.D() && "one feature name per HMM dimension");
  WriteFileAtomic(path, HmmSkillModelToJson(model));
}

HmmSkillModel LoadHmmSkillModel(const std::string& path, const ModelLimits& limits) {
  return ParseHmmSkillModel(ReadFileLimited(path, limits.max_file_bytes), path, limits);
}

}  // namespace hst::core
