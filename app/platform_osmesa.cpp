// Platform for the headless paths (skilltrainer-cli, screenshot tests): an OSMesa off-screen
// buffer, no window system, no display. Input comes only from scripts (ui::ApplyInput).
#include <imgui.h>

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>

#include "app/osmesa_context.h"
#include "app/platform.h"

namespace hst::app {

struct Platform::Impl {
  OsmesaContext context;
};

Platform::Platform() : impl_(std::make_unique<Impl>()) {}
Platform::~Platform() = default;

bool Platform::Open(const PlatformOptions& options, std::string* error) {
  return impl_->context.Create(options.width, options.height, error);
}

float Platform::ContentScale() const { return 1.0f; }

void Platform::InitImGui() { ImGui::GetIO().BackendPlatformName = "hst_osmesa"; }
void Platform::ShutdownImGui() { ImGui::GetIO().BackendPlatformName = nullptr; }

bool Platform::PollEvents() { return true; }

void Platform::NewImGuiFrame() {
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(impl_->context.width()), static_cast<float>(impl_->context.height()));
  io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
}

void Platform::FramebufferSize(int* width, int* height) const {
  *width = impl_->context.width();
  *height = impl_->context.height();
}

Image Platform::ReadPixels() const {
  Image image;
  image.width = impl_->context.width();
  image.height = impl_->context.height();
  image.rgba = impl_->context.ReadPixelsTopDown();
  return image;
}

void Platform::Present() { glFinish(); }

bool Platform::HasSize(int width, int height) const {
  return impl_->context.width() == width && impl_->context.height() == height;
}

}  // namespace hst::app
