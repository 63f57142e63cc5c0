// MuJoCo's renderer off-screen: the top camera's view of the hand and disk as an image.
//
// Links no GL library and makes no context: it renders into whatever OpenGL context the
// executable made current (OSMesa in skilltrainer-cli and the rendering tests; MuJoCo's GL loader
// finds it in-process). Create, use and destroy it with that same context current.
#pragma once

#include <memory>

#include "devices/spinning/spin_image.h"
#include "devices/spinning/spin_model.h"

namespace hst::spin {

// true when some OpenGL context (OSMesa, GLX or EGL) is current on this thread
bool HasCurrentGlContext();

class SceneRenderer {
 public:
  // the frame is the model's off-screen size (MJCF visual/global offwidth x offheight);
  // throws std::runtime_error when no GL context is current
  explicit SceneRenderer(const SpinModel& model);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // the top camera's view of the model's current state, RGB, rows top-down
  Image Render(SpinModel& model);
  int width() const;
  int height() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hst::spin
