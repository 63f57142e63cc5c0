#include "core/mixture_pass.h"

#include <cstdlib>
#include <cstring>
#include <initializer_list>

namespace hst::core {

// defined in core/mixture_pass_<isa>.cpp; null when the build has no compiler support
MixturePassFn MixturePassBaselineImpl();
MixturePassFn MixturePassAvx2Impl();
MixturePassFn MixturePassAvx512Impl();

namespace {

bool CpuHas(MixturePassIsa isa) {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  __builtin_cpu_init();
  switch (isa) {
    case MixturePassIsa::kBaseline: return true;
    case MixturePassIsa::kAvx2: return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case MixturePassIsa::kAvx512: return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("fma");
  }
  return false;
#else
  return isa == MixturePassIsa::kBaseline;
#endif
}

MixturePassIsa ChooseIsa() {
  // HST_ISA caps the choice (benchmarks and tests of the narrower paths)
  MixturePassIsa cap = MixturePassIsa::kAvx512;
  if (const char* env = std::getenv("HST_ISA")) {
    if (std::strcmp(env, "baseline") == 0) cap = MixturePassIsa::kBaseline;
    if (std::strcmp(env, "avx2") == 0) cap = MixturePassIsa::kAvx2;
  }
  for (MixturePassIsa isa : {MixturePassIsa::kAvx512, MixturePassIsa::kAvx2})
    if (isa <= cap && MixturePassFor(isa) != nullptr) return isa;
  return MixturePassIsa::kBaseline;
}

}  // namespace

std::size_t MixturePassScratchSize(int dim, int components) {
  const std::size_t d = static_cast<std::size_t>(dim);
  const std::size_t k = static_cast<std::size_t>(components);
  const std::size_t tile = kMixturePassTile;
  const std::size_t vectors = 1 + k * (1 + d + d * d) + 2 * d;
  return (k + 2) * tile + vectors * kMixturePassMaxLanes;
}

MixturePassFn MixturePassFor(MixturePassIsa isa) {
  if (!CpuHas(isa)) return nullptr;
  switch (isa) {
    case MixturePassIsa::kBaseline: return MixturePassBaselineImpl();
    case MixturePassIsa::kAvx2: return MixturePassAvx2Impl();
    case MixturePassIsa::kAvx512: return MixturePassAvx512Impl();
  }
  return nullptr;
}

MixturePassIsa BestMixturePassIsa() {
  static const MixturePassIsa isa = ChooseIsa();
  return isa;
}

MixturePassFn BestMixturePass() {
  static const MixturePassFn fn = MixturePassFor(BestMixturePassIsa());
  return fn;
}

const char* MixturePassIsaName(MixturePassIsa isa) {
  switch (isa) {
    case MixturePassIsa::kBaseline: return "baseline";
    case MixturePassIsa::kAvx2: return "avx2";
    case MixturePassIsa::kAvx512: return "avx512";
  }
  return "?";
}

}  // namespace hst::core
