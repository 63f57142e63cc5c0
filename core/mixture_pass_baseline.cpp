// The mixture pass for the baseline instruction set of the build (SSE2 on x86-64), two lanes.
#include "core/mixture_pass.h"

namespace hst::core::mixture_pass_baseline {

constexpr int kLanes = 2;
#include "core/mixture_pass_impl.h"

}  // namespace hst::core::mixture_pass_baseline

namespace hst::core {

MixturePassFn MixturePassBaselineImpl() { return &mixture_pass_baseline::PassAnyDimension; }

}  // namespace hst::core
