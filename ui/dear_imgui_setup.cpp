#include "ui/imgui_setup.h"

#include <imgui.h>
#include <stb/stb_truetype.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

#include "ui/keys.h"

namespace hst::ui {

namespace {

// Latin-1, Greek (sigma, mu, lambda), dashes and bullets, arrows, minus, <= and >=
constexpr ImWchar kGlyphRanges[] = {
    0x0020, 0x00FF, 0x0370, 0x03FF, 0x2010, 0x2027, 0x2190, 0x2193, 0x2212, 0x2212, 0x2264, 0x2265, 0,
};

std::uint64_t Fnv1a(const std::vector<unsigned char>& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char b : bytes) h = (h ^ b) * 1099511628211ull;
  return h;
}

// read a TTF and check it with the same stb_truetype ImGui will use: ImGui asserts (aborts) on a
// file it cannot open or parse, so every failure has to be caught here
bool LoadTtf(const std::string& path, std::vector<unsigned char>* bytes, std::string* why) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *why = "cannot open " + path;
    return false;
  }
  bytes->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (bytes->size() < 12) {
    *why = path + " is not a TrueType font (too short)";
    return false;
  }
  const int offset = stbtt_GetFontOffsetForIndex(bytes->data(), 0);
  stbtt_fontinfo info;
  if (offset < 0 || !stbtt_InitFont(&info, bytes->data(), offset)) {
    *why = path + " is not a TrueType font stb_truetype can read";
    return false;
  }
  return true;
}

ImFont* AddTtf(const std::vector<unsigned char>& bytes, float size_px) {
  ImFontConfig config;
  // the atlas frees what it owns with ImGui::MemFree, so hand it an ImGui allocation
  void* data = ImGui::MemAlloc(bytes.size());
  std::copy(bytes.begin(), bytes.end(), static_cast<unsigned char*>(data));
  config.FontDataOwnedByAtlas = true;
  return ImGui::GetIO().Fonts->AddFontFromMemoryTTF(data, static_cast<int>(bytes.size()), size_px, &config,
                                                     kGlyphRanges);
}

std::string BoldPathFor(const std::string& regular) {
  const std::string suffix = ".ttf";
  if (regular.size() > suffix.size() && regular.compare(regular.size() - suffix.size(), suffix.size(), suffix) == 0)
    return regular.substr(0, regular.size() - suffix.size()) + "-Bold.ttf";
  return regular;
}

void LoadFonts(const UiOptions& options, FontReport* report) {
  ImFontAtlas& atlas = *ImGui::GetIO().Fonts;
  const float size = options.font_size_px * options.content_scale;
  const std::string path = options.font_path.empty() ? DefaultFontPath() : options.font_path;
  std::vector<unsigned char> regular, bold;
  std::string why;
  if (LoadTtf(path, &regular, &why)) {
    AddTtf(regular, size);
    const std::string bold_path = options.bold_font_path.empty() ? BoldPathFor(path) : options.bold_font_path;
    std::string bold_why;
    // headings fall back to the regular face, a size step up
    AddTtf(LoadTtf(bold_path, &bold, &bold_why) ? bold : regular, size * 1.2f);
    if (atlas.Build()) {
      report->fallback = false;
      report->path = path;
      report->digest = Fnv1a(regular);
      return;
    }
    why = "the font atlas could not be built from " + path;
    atlas.Clear();
  }
  // the built-in ProggyClean is a 13 px bitmap font: scale it as a whole
  ImFontConfig config;
  config.SizePixels = 13.0f * options.content_scale;
  atlas.AddFontDefault(&config);
  atlas.Build();
  report->fallback = true;
  report->path.clear();
  report->digest = 0;
  report->notice = "using ImGui's built-in font: " + why + " (install fonts-dejavu-core)";
  std::fprintf(stderr, "skilltrainer: %s\n", report->notice.c_str());
}

// the house style: ImGui's dark theme, a little rounder and roomier, scaled as a whole
void ApplyStyle(float scale) {
  ImGuiStyle& style = ImGui::GetStyle();
  ImGui::StyleColorsDark(&style);
  style.WindowRounding = 0.0f;
  style.ChildRounding = 3.0f;
  style.FrameRounding = 3.0f;
  style.GrabRounding = 3.0f;
  style.TabRounding = 3.0f;
  style.WindowBorderSize = 0.0f;
  style.FramePadding = ImVec2(8, 4);
  style.ItemSpacing = ImVec2(8, 6);
  style.WindowPadding = ImVec2(10, 10);
  style.Colors[ImGuiCol_WindowBg] = ImVec4(0.09f, 0.10f, 0.12f, 1.0f);
  style.Colors[ImGuiCol_ChildBg] = ImVec4(0.11f, 0.12f, 0.14f, 1.0f);
  style.ScaleAllSizes(scale);
}

}  // namespace

const char* DefaultFontPath() { return HST_DEFAULT_FONT; }

ImGuiContext* CreateUiContext(const UiOptions& options, FontReport* fonts) {
  IMGUI_CHECKVERSION();
  ImGuiContext* context = ImGui::CreateContext();
  ImGui::SetCurrentContext(context);
  ImGuiIO& io = ImGui::GetIO();
  // the layout is fixed full-screen panels: nothing to restore, and no imgui.ini in the cwd
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  io.ConfigInputTextCursorBlink = false;
  io.ConfigFlags |= ImGuiConfigFlags_NavEnableKeyboard;
  MapImGuiKeys(io);
  ApplyStyle(options.content_scale);
  FontReport report;
  LoadFonts(options, &report);
  if (fonts) *fonts = report;
  return context;
}

void DestroyUiContext(ImGuiContext* context) {
  if (context) ImGui::DestroyContext(context);
}

ImFont* HeadingFont() {
  ImFontAtlas* atlas = ImGui::GetIO().Fonts;
  return atlas->Fonts.Size > 1 ? atlas->Fonts[1] : atlas->Fonts[0];
}

}  // namespace hst::ui
