// The mixture pass for AVX2 + FMA, four lanes. This file alone is compiled with -mavx2 -mfma
// (core/CMakeLists.txt); it runs only after a CPU check (core/mixture_pass.cpp).
#include "core/mixture_pass.h"

#if defined(__AVX2__) && defined(__FMA__)
namespace hst::core::mixture_pass_avx2 {

constexpr int kLanes = 4;
#include "core/mixture_pass_impl.h"

}  // namespace hst::core::mixture_pass_avx2
#endif

namespace hst::core {

MixturePassFn MixturePassAvx2Impl() {
#if defined(__AVX2__) && defined(__FMA__)
  return &mixture_pass_avx2::PassAnyDimension;
#else
  return nullptr;
#endif
}

}  // namespace hst::core
