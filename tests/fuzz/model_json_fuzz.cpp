// Model JSON (core/model_io.h): any bytes either load as a model that passes ValidateMixture and
// reloads from its own JSON text unchanged, or give an InputError naming the file.
#include "core/model_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hst;
  core::ModelLimits limits;
  limits.max_components = 64;  // small limits, so the fuzzer reaches them
  limits.max_dimensions = 16;
  limits.max_numbers = 4096;
  core::SkillModel model;
  try {
    model = core::ParseSkillModel(fuzz::AsText(data, size), fuzz::kSourceName, limits);
  } catch (const core::InputError& e) {
    fuzz::CheckRejection(e);
    return 0;
  }
  fuzz::Check(static_cast<int>(model.features.size()) == model.D(), "features and D disagree");
  try {
    core::ValidateMixture(model.gmm, fuzz::kSourceName, limits);
  } catch (const core::InputError&) {
    fuzz::Fail("a loaded model fails ValidateMixture");
  }
  const std::string text = core::SkillModelToJson(model);
  core::SkillModel back;
  try {
    back = core::ParseSkillModel(text, fuzz::kSourceName, limits);
  } catch (const core::InputError& e) {
    fuzz::Fail(std::string("a loaded model's own JSON does not reload: ") + e.what());
  }
  fuzz::Check(core::SkillModelToJson(back) == text, "a model's JSON changes on reload");
  return 0;
}
