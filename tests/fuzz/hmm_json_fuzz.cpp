// HMM JSON (core/hmm_io.h): any bytes either load as an HMM whose initial distribution and
// transition rows are distributions and which reloads from its own JSON text unchanged, or give
// an InputError naming the file.
#include <cmath>

#include "core/hmm_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hst;
  core::ModelLimits limits;
  limits.max_components = 64;  // small limits, so the fuzzer reaches them
  limits.max_dimensions = 16;
  limits.max_numbers = 4096;
  core::HmmSkillModel model;
  try {
    model = core::ParseHmmSkillModel(fuzz::AsText(data, size), fuzz::kSourceName, limits);
  } catch (const core::InputError& e) {
    fuzz::CheckRejection(e);
    return 0;
  }
  const int K = model.K();
  fuzz::Check(model.hmm.transition.rows() == K && model.hmm.transition.cols() == K, "transition is not K x K");
  fuzz::Check(model.hmm.initial.size() == K, "initial is not K long");
  fuzz::Check((model.hmm.transition.array() >= 0).all() && (model.hmm.initial.array() >= 0).all(),
              "a probability is negative");
  for (int k = 0; k < K; ++k)
    fuzz::Check(std::abs(model.hmm.transition.row(k).sum() - 1.0) < 1e-5, "a transition row does not sum to 1");
  fuzz::Check(std::abs(model.hmm.initial.sum() - 1.0) < 1e-5, "initial does not sum to 1");
  const std::string text = core::HmmSkillModelToJson(model);
  core::HmmSkillModel back;
  try {
    back = core::ParseHmmSkillModel(text, fuzz::kSourceName, limits);
  } catch (const core::InputError& e) {
    fuzz::Fail(std::string("a loaded HMM's own JSON does not reload: ") + e.what());
  }
  fuzz::Check(core::HmmSkillModelToJson(back) == text, "an HMM's JSON changes on reload");
  return 0;
}
