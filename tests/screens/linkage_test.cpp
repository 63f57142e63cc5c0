// The GL rule, checked on the built programs: in one executable whichever of libGL / libOSMesa
// comes first owns gl*, so each names exactly one of them.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

namespace hst::test {
namespace {

// the shared libraries a program needs, as ldd lists them
std::string Ldd(const std::string& path) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(("ldd '" + path + "' 2>&1").c_str(), "r"), pclose);
  if (!pipe) return out;
  std::array<char, 512> buf;
  while (fgets(buf.data(), buf.size(), pipe.get())) out += buf.data();
  return out;
}

bool Has(const std::string& ldd, const char* lib) { return ldd.find(lib) != std::string::npos; }

TEST(GlLinkage, HeadlessCliUsesOsmesaAndNeverLibGl) {
  const std::string l = Ldd(HST_CLI_PATH);
  EXPECT_TRUE(Has(l, "libOSMesa.so")) << l;
  EXPECT_FALSE(Has(l, "libGL.so")) << l;
  EXPECT_FALSE(Has(l, "libOpenGL.so")) << l;
  EXPECT_FALSE(Has(l, "libglfw")) << l;
}

TEST(GlLinkage, WindowAppUsesLibGlAndNeverOsmesa) {
  const std::string l = Ldd(HST_APP_PATH);
  EXPECT_TRUE(Has(l, "libGL.so") || Has(l, "libOpenGL.so")) << l;
  EXPECT_TRUE(Has(l, "libglfw")) << l;
  EXPECT_FALSE(Has(l, "libOSMesa")) << l;
}

TEST(GlLinkage, ScreenshotTestsUseOsmesaOnly) {
  // OpenCV pulls in libGLX (glX* only, no gl*), which is harmless; libGL itself must not appear
  const std::string l = Ldd(std::filesystem::read_symlink("/proc/self/exe").string());
  EXPECT_TRUE(Has(l, "libOSMesa.so")) << l;
  EXPECT_FALSE(Has(l, "libGL.so")) << l;
  EXPECT_FALSE(Has(l, "libOpenGL.so")) << l;
}

}  // namespace
}  // namespace hst::test
