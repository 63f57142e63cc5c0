#include "devices/spinning/scene_renderer.h"

#include <dlfcn.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace hst::spin {

bool HasCurrentGlContext() {
  // ask whichever context API is in the process; none is linked here, so look them up
  for (const char* query : {"OSMesaGetCurrentContext", "glXGetCurrentContext", "eglGetCurrentContext"}) {
    using GetCurrent = void* (*)();
    if (auto fn = reinterpret_cast<GetCurrent>(::dlsym(RTLD_DEFAULT, query)); fn && fn()) return true;
  }
  return false;
}

struct SceneRenderer::Impl {
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  mjrRect viewport{0, 0, 0, 0};
  std::vector<unsigned char> rgb;
};

SceneRenderer::SceneRenderer(const SpinModel& model) : impl_(std::make_unique<Impl>()) {
  // without a context MuJoCo's GL loader fails inside mjr_makeContext and exits the process
  if (!HasCurrentGlContext())
    throw std::runtime_error("rendered vision needs a current OpenGL context (create an OSMesa context first)");
  const mjModel* m = model.model();
  mjv_defaultScene(&impl_->scene);
  mjv_defaultCamera(&impl_->camera);
  mjv_defaultOption(&impl_->option);
  mjr_defaultContext(&impl_->context);
  mjv_makeScene(m, &impl_->scene, 2000);
  mjr_makeContext(m, &impl_->context, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &impl_->context);
  impl_->camera.type = mjCAMERA_FIXED;
  impl_->camera.fixedcamid = model.camera_id();
  impl_->viewport = mjr_maxViewport(&impl_->context);
  impl_->rgb.resize(static_cast<size_t>(impl_->viewport.width) * impl_->viewport.height * 3);
}

SceneRenderer::~SceneRenderer() {
  mjr_freeContext(&impl_->context);
  mjv_freeScene(&impl_->scene);
}

int SceneRenderer::width() const { return impl_->viewport.width; }
int SceneRenderer::height() const { return impl_->viewport.height; }

Image SceneRenderer::Render(SpinModel& model) {
  Impl& r = *impl_;
  mjr_setBuffer(mjFB_OFFSCREEN, &r.context);
  mjv_updateScene(model.model(), model.data(), &r.option, nullptr, &r.camera, mjCAT_ALL, &r.scene);
  mjr_render(r.viewport, &r.scene, &r.context);
  mjr_readPixels(r.rgb.data(), nullptr, r.viewport, &r.context);
  // hand the default framebuffer back to whoever else draws in this context
  mjr_setBuffer(mjFB_WINDOW, &r.context);
  // GL rows come bottom-up
  Image image;
  image.width = r.viewport.width;
  image.height = r.viewport.height;
  image.channels = 3;
  image.pixels.resize(r.rgb.size());
  const size_t row = static_cast<size_t>(image.width) * 3;
  for (int y = 0; y < image.height; ++y)
    std::copy_n(r.rgb.data() + (image.height - 1 - y) * row, row, image.pixels.data() + y * row);
  return image;
}

}  // namespace hst::spin
