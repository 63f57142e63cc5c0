#include "devices/spinning/spin_model.h"
#include "devices/spinning/vision_backend.h"

namespace hst::spin {

std::optional<double> TruthVision::MeasureAngle(SpinModel& model, core::SpinRandom& noise) {
  return model.DiskAngle_rad() + noise_sd_rad_ * noise.Normal();
}

}  // namespace hst::spin
