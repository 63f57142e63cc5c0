#include "app/osmesa_context.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/osmesa.h>

#include <cstring>

namespace hst::app {

OsmesaContext::~OsmesaContext() {
  if (context_) OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

bool OsmesaContext::Create(int width, int height, std::string* error) {
  if (context_) return Resize(width, height, error);
  // compatibility profile: the ImGui OpenGL2 backend and MuJoCo's renderer both need it
  context_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!context_) {
    *error = "could not create an OSMesa context (is libosmesa6 installed?)";
    return false;
  }
  return Resize(width, height, error);
}

bool OsmesaContext::Resize(int width, int height, std::string* error) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
    *error = "off-screen size " + std::to_string(width) + "x" + std::to_string(height) +
             " is out of range (1..16384)";
    return false;
  }
  width_ = width;
  height_ = height;
  buffer_.assign(static_cast<size_t>(width) * height * 4, 0);
  return MakeCurrent(error);
}

bool OsmesaContext::MakeCurrent(std::string* error) {
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), buffer_.data(), GL_UNSIGNED_BYTE,
                         width_, height_)) {
    *error = "OSMesaMakeCurrent failed for a " + std::to_string(width_) + "x" +
             std::to_string(height_) + " buffer";
    return false;
  }
  return true;
}

std::vector<std::uint8_t> OsmesaContext::ReadPixelsTopDown() const {
  glFinish();
  // OSMesa's buffer is bottom-up (Y_UP); flip the rows so row 0 is the top of the image
  const size_t row = static_cast<size_t>(width_) * 4;
  std::vector<std::uint8_t> out(buffer_.size());
  for (int y = 0; y < height_; ++y)
    std::memcpy(out.data() + static_cast<size_t>(y) * row,
                buffer_.data() + static_cast<size_t>(height_ - 1 - y) * row, row);
  return out;
}

}  // namespace hst::app
