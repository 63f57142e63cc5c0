// An off-screen OpenGL context on OSMesa (Mesa's llvmpipe): no X server, no display.
//
// Only executables link OSMesa (see the GL note in the top CMakeLists.txt): the headless paths of
// skilltrainer-cli create one of these, make it current, and then the same rendering code as the
// window app (ui/, MuJoCo's renderer) draws into it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hst::app {

class OsmesaContext {
 public:
  OsmesaContext() = default;
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  // create an RGBA context with a 24-bit depth and 8-bit stencil buffer of the given size and make
  // it current on this thread; false with *error filled on failure
  bool Create(int width, int height, std::string* error);
  // resize the default framebuffer (the context stays current)
  bool Resize(int width, int height, std::string* error);
  bool MakeCurrent(std::string* error);

  int width() const { return width_; }
  int height() const { return height_; }
  // the default framebuffer after glFinish(), RGBA, rows top-down (width x height x 4 bytes)
  std::vector<std::uint8_t> ReadPixelsTopDown() const;

 private:
  void* context_ = nullptr;           // OSMesaContext
  std::vector<std::uint8_t> buffer_;  // the colour buffer OSMesa renders into, rows bottom-up
  int width_ = 0;
  int height_ = 0;
};

}  // namespace hst::app
