// Teacher mode's pictures as plain data: the GMR reproduction of a skill model, and the 3-D scene
// (workspace box, demonstrations, the demo being recorded, GMM 1σ/2σ ellipsoids, GMR mean with
// its 2σ tube, the grip and its force). Pure functions of the state, so tests check them without GL.
#pragma once

#include "core/skill_model.h"
#include "ui/app_state.h"
#include "ui/scene_description.h"

namespace hst::ui {

// GMR of the model's x, y, z given its input over the input range (or the components' span when
// the model has none), `samples` queries; throws InputError when the model has no x, y, z features
ReproductionView ReproduceSkill(const core::SkillModel& model, int samples = 200);

// the spatial part (x, y, z) of component k: mean (m) and covariance (m^2); false when the model
// has no x, y, z features
bool SpatialComponent(const core::SkillModel& model, int k, Eigen::Vector3d* mean_D_m, Eigen::Matrix3d* cov_m2);

// what teacher mode's 3-D view shows for this state
SceneDescription TeacherScene(const AppState& state);

}  // namespace hst::ui
