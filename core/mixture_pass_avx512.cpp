// The mixture pass for AVX-512F, eight lanes. This file alone is compiled with -mavx512f -mfma
// (core/CMakeLists.txt); it runs only after a CPU check (core/mixture_pass.cpp).
#include "core/mixture_pass.h"

#if defined(__AVX512F__)
namespace hst::core::mixture_pass_avx512 {

constexpr int kLanes = 8;
#include "core/mixture_pass_impl.h"

}  // namespace hst::core::mixture_pass_avx512
#endif

namespace hst::core {

MixturePassFn MixturePassAvx512Impl() {
#if defined(__AVX512F__)
  return &mixture_pass_avx512::PassAnyDimension;
#else
  return nullptr;
#endif
}

}  // namespace hst::core
