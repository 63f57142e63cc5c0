// The rendered camera in action: one closed-loop catch with MuJoCo-rendered frames and aruco,
// compared frame by frame with the true disk angle, plus a filmstrip of the phases (like
// docs/spinning-prototype.png). Needs a current GL context.
#pragma once

#include <cstdint>

#include "core/spin_params.h"
#include "devices/spinning/spin_experiment.h"
#include "devices/spinning/spin_report.h"

namespace hst::spin {

CameraCheck RunCameraCheck(SpinModel& model, const core::SpinParams& params, const SpinMotion& motion,
                           double target_deg, double delay_s, std::uint64_t seed);

}  // namespace hst::spin
