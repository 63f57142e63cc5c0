// Keys and key chords, the same in the window app and off-screen.
//
// ImGui 1.86 has no key enum of its own beyond the 22 ImGuiKey_ navigation keys: a backend writes
// io.KeysDown[native index]. The GLFW backend uses GLFW key codes as the native indices, so our
// Key values ARE GLFW key codes (checked by static_asserts in app/platform_glfw.cpp) and the
// headless path and scripts write the same indices. This header does not include GLFW.
#pragma once

#include <optional>
#include <string>
#include <string_view>

struct ImGuiIO;

namespace hst::ui {

enum class Key : int {
  kSpace = 32,
  k0 = 48, k1, k2, k3, k4, k5, k6, k7, k8, k9,
  kA = 65, kB, kC, kD, kE, kF, kG, kH, kI, kJ, kK, kL, kM,
  kN, kO, kP, kQ, kR, kS, kT, kU, kV, kW, kX, kY, kZ,
  kEscape = 256, kEnter, kTab, kBackspace, kInsert, kDelete, kRight, kLeft, kDown, kUp,
  kPageUp, kPageDown, kHome, kEnd,
  kF1 = 290, kF2, kF3, kF4, kF5, kF6, kF7, kF8, kF9, kF10, kF11, kF12,
  kKeypadEnter = 335,
  kLeftShift = 340, kLeftCtrl, kLeftAlt, kLeftSuper, kRightShift, kRightCtrl, kRightAlt,
};

// a key with modifiers, e.g. ctrl+q
struct Chord {
  Key key = Key::kSpace;
  bool ctrl = false;
  bool shift = false;
  bool alt = false;
  bool operator==(const Chord&) const = default;
};

// "F5", "Escape", "Q", "Enter" ...; the names ParseKey accepts
std::string KeyName(Key key);
std::optional<Key> ParseKey(std::string_view name);  // case-insensitive
// "ctrl+shift+s" <-> Chord; modifiers in any order, case-insensitive
std::string ChordName(const Chord& chord);
std::optional<Chord> ParseChord(std::string_view text);

// point io.KeyMap[ImGuiKey_*] at our Key indices (what the GLFW backend does with GLFW codes)
void MapImGuiKeys(ImGuiIO& io);

// was the chord pressed this frame (key went down with exactly these modifiers)
bool ChordPressed(const Chord& chord);

}  // namespace hst::ui
