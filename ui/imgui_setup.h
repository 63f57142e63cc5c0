// The ImGui context the whole app draws with: settings that make frames deterministic (no ini
// file, no blinking cursor, a fixed key map), the house style, and the fonts (DejaVu Sans from
// Debian's fonts-dejavu-core rasterised by stb_truetype, or ImGui's built-in font with a notice).
#pragma once

#include <cstdint>
#include <string>

struct ImFont;
struct ImGuiContext;

namespace hst::ui {

// clang-format off
struct UiOptions {
  float content_scale = 1.0f;                // monitor content scale (GLFW); 1 off-screen
  std::string font_path;                     // regular TTF; empty = the DejaVu Sans default
  std::string bold_font_path;                // headings; empty = DejaVu Sans Bold next to it
  float font_size_px = 15.0f;                // before scaling
};

struct FontReport {
  bool fallback = false;                     // true: ImGui's built-in font is in use
  std::string notice;                        // why, for the log and the status bar
  std::string path;                          // TTF in use, empty with the fallback
  std::uint64_t digest = 0;                  // FNV-1a of the TTF bytes (goldens record it)
};
// clang-format on

// create and make current a context configured for the app; *fonts says which font was loaded
ImGuiContext* CreateUiContext(const UiOptions& options, FontReport* fonts);
void DestroyUiContext(ImGuiContext* context);

// the heading font (bold, larger) or the default font when only one is loaded
ImFont* HeadingFont();

// the default regular font path (fonts-dejavu-core)
const char* DefaultFontPath();

}  // namespace hst::ui
