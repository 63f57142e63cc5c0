// Gesture definitions (core/gesture.h, assets/gestures/*.json): any bytes either load as a
// gesture that reloads from its own JSON and performs inside the workspace box with finite
// positions, or give an InputError naming the file.
#include <cmath>

#include "core/gesture.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hst;
  core::Gesture gesture;
  try {
    gesture = core::ParseGesture(fuzz::AsText(data, size), fuzz::kSourceName);
  } catch (const core::InputError& e) {
    fuzz::CheckRejection(e);
    return 0;
  }
  const std::string text = core::GestureToJson(gesture);
  try {
    fuzz::Check(core::GestureToJson(core::ParseGesture(text, fuzz::kSourceName)) == text,
                "a gesture's JSON changes on reload");
  } catch (const core::InputError& e) {
    fuzz::Fail(std::string("a loaded gesture's own JSON does not reload: ") + e.what());
  }
  // a performance stays finite and inside the box at every time, also with a clumsy performer
  const core::GesturePath path =
      core::PlanPerformance(gesture, core::HumanVariability().Scaled(3.0), static_cast<std::uint64_t>(size));
  fuzz::Check(std::isfinite(path.duration_s) && path.duration_s > 0, "a performance has no finite duration");
  const double box = core::kGestureWorkspaceHalfWidth_m + 1e-12;
  for (int i = 0; i <= 64; ++i) {
    const double t_s = path.duration_s * i / 64.0;
    const Eigen::Vector3d p = path.PositionAt(t_s);
    fuzz::Check(p.allFinite() && p.cwiseAbs().maxCoeff() <= box, "a performed position leaves the workspace box");
    fuzz::Check(path.VelocityAt(t_s).allFinite(), "a performed velocity is not finite");
  }
  return 0;
}
