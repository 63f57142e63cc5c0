#include "tests/screens/golden.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace hst::test {

namespace {

bool EnvIs(const char* name, const char* value) {
  const char* v = std::getenv(name);
  return v && std::string(v) == value;
}

nlohmann::json ToJson(const Tolerance& t) {
  return {{"per_channel", t.per_channel}, {"max_frac", t.max_frac}, {"shift", t.shift}};
}

nlohmann::json ToJson(const Region& r, bool with_tolerance) {
  nlohmann::json j = {{"name", r.name}, {"rect", {r.rect.x, r.rect.y, r.rect.width, r.rect.height}}};
  if (with_tolerance) j["tolerance"] = ToJson(r.tolerance);
  return j;
}

std::string SidecarPath(const std::string& name) {
  return std::string(HST_TESTS_DIR) + "/golden/" + name + ".json";
}

void WriteSidecar(const std::string& name, const cv::Mat& image, const ComparePolicy& policy, const RenderInfo& info) {
  nlohmann::json j = {{"name", name},
                      {"width", image.cols},
                      {"height", image.rows},
                      {"gl_renderer", info.gl_renderer},
                      {"gl_version", info.gl_version},
                      {"font", info.font},
                      {"font_digest", info.font_digest},
                      {"chrome", ToJson(policy.chrome)},
                      {"regions", nlohmann::json::array()},
                      {"masks", nlohmann::json::array()}};
  for (const Region& r : policy.regions) j["regions"].push_back(ToJson(r, true));
  for (const Region& m : policy.masks) j["masks"].push_back(ToJson(m, false));
  std::ofstream(SidecarPath(name)) << j.dump(2) << "\n";
}

// what differs between the renderer the golden was made with and this one
std::string RendererNote(const std::string& name, const RenderInfo& info) {
  std::ifstream in(SidecarPath(name));
  if (!in) return "no sidecar " + SidecarPath(name) + "\n";
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    return "unreadable sidecar " + SidecarPath(name) + ": " + e.what() + "\n";
  }
  std::string note;
  const auto differs = [&](const char* key, const std::string& now) {
    const std::string then = j.value(key, std::string());
    if (then != now) note += std::string("  ") + key + ": golden made with \"" + then + "\", now \"" + now + "\"\n";
  };
  differs("gl_renderer", info.gl_renderer);
  differs("gl_version", info.gl_version);
  differs("font", info.font);
  if (j.value("font_digest", std::uint64_t{0}) != info.font_digest) note += "  font file differs from the golden's\n";
  return note.empty() ? "" : "the renderer differs from the golden's (regenerate on purpose if this is expected):\n" + note;
}

}  // namespace

std::string TestOutputDir() {
  const std::string dir = HST_TEST_OUTPUT_DIR;
  std::filesystem::create_directories(dir);
  return dir;
}

std::string GoldenPath(const std::string& name) { return std::string(HST_TESTS_DIR) + "/golden/" + name + ".png"; }

::testing::AssertionResult MatchesGolden(const std::string& name, const cv::Mat& actual, const ComparePolicy& policy,
                                         const RenderInfo& info) {
  const std::string golden_path = GoldenPath(name);
  if (EnvIs("HST_UPDATE_GOLDENS", "1")) {
    if (EnvIs("CI", "true"))
      return ::testing::AssertionFailure() << "refusing HST_UPDATE_GOLDENS=1 with CI=true: goldens are updated "
                                              "deliberately on a developer machine, never by CI";
    std::filesystem::create_directories(std::filesystem::path(golden_path).parent_path());
    if (!cv::imwrite(golden_path, actual, {cv::IMWRITE_PNG_COMPRESSION, 9}))
      return ::testing::AssertionFailure() << "cannot write " << golden_path;
    WriteSidecar(name, actual, policy, info);
    std::printf("updated golden %s (%dx%d, %s)\n", golden_path.c_str(), actual.cols, actual.rows,
                info.gl_renderer.c_str());
    return ::testing::AssertionSuccess();
  }

  const std::string out = TestOutputDir();
  const std::string actual_path = out + "/" + name + ".actual.png";
  const cv::Mat golden = cv::imread(golden_path, cv::IMREAD_COLOR);
  if (golden.empty()) {
    cv::imwrite(actual_path, actual);
    return ::testing::AssertionFailure() << "no golden " << golden_path << "; the actual image is " << actual_path
                                         << "\nlook at it, then create the golden with HST_UPDATE_GOLDENS=1 ctest -R "
                                            "screens";
  }
  const CompareResult r = CompareImages(golden, actual, policy);
  if (r.ok) return ::testing::AssertionSuccess();

  const std::string golden_copy = out + "/" + name + ".golden.png", heat_path = out + "/" + name + ".heat.png";
  cv::imwrite(actual_path, actual);
  cv::imwrite(golden_copy, golden);
  if (!r.heat.empty()) cv::imwrite(heat_path, r.heat);
  return ::testing::AssertionFailure() << "screen \"" << name << "\" does not match its golden\n"
                                       << r.message << "  golden: " << golden_path << "\n  actual: " << actual_path
                                       << "\n  heat:   " << heat_path << "\n"
                                       << RendererNote(name, info);
}

}  // namespace hst::test
