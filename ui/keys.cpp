#include "ui/keys.h"

#include <imgui.h>

#include <algorithm>
#include <cctype>
#include <vector>

namespace hst::ui {

namespace {

struct NamedKey {
  Key key;
  const char* name;
};

// the keys with names that are not a single letter or digit
constexpr NamedKey kNamed[] = {
    {Key::kSpace, "Space"},     {Key::kEscape, "Escape"},     {Key::kEnter, "Enter"},
    {Key::kTab, "Tab"},         {Key::kBackspace, "Backspace"}, {Key::kInsert, "Insert"},
    {Key::kDelete, "Delete"},   {Key::kRight, "Right"},       {Key::kLeft, "Left"},
    {Key::kDown, "Down"},       {Key::kUp, "Up"},             {Key::kPageUp, "PageUp"},
    {Key::kPageDown, "PageDown"}, {Key::kHome, "Home"},       {Key::kEnd, "End"},
    {Key::kKeypadEnter, "KeypadEnter"},
};

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

std::string KeyName(Key key) {
  const int k = static_cast<int>(key);
  if ((k >= '0' && k <= '9') || (k >= 'A' && k <= 'Z')) return std::string(1, static_cast<char>(k));
  if (key >= Key::kF1 && key <= Key::kF12) return "F" + std::to_string(k - static_cast<int>(Key::kF1) + 1);
  for (const NamedKey& n : kNamed)
    if (n.key == key) return n.name;
  return "Key" + std::to_string(k);
}

std::optional<Key> ParseKey(std::string_view name) {
  const std::string s = Lower(name);
  if (s.size() == 1 && std::isalnum(static_cast<unsigned char>(s[0])))
    return static_cast<Key>(std::toupper(static_cast<unsigned char>(s[0])));
  // F1..F12: one or two digits (std::stoi threw on "f99999999999", found by fuzzing)
  if ((s.size() == 2 || s.size() == 3) && s[0] == 'f' && std::all_of(s.begin() + 1, s.end(), ::isdigit)) {
    const int n = s.size() == 2 ? s[1] - '0' : (s[1] - '0') * 10 + (s[2] - '0');
    if (n >= 1 && n <= 12) return static_cast<Key>(static_cast<int>(Key::kF1) + n - 1);
  }
  if (s == "esc") return Key::kEscape;
  if (s == "return") return Key::kEnter;
  for (const NamedKey& n : kNamed)
    if (Lower(n.name) == s) return n.key;
  return std::nullopt;
}

std::string ChordName(const Chord& chord) {
  std::string s;
  if (chord.ctrl) s += "Ctrl+";
  if (chord.shift) s += "Shift+";
  if (chord.alt) s += "Alt+";
  return s + KeyName(chord.key);
}

std::optional<Chord> ParseChord(std::string_view text) {
  Chord chord;
  std::vector<std::string> parts;
  size_t start = 0;
  // "ctrl++" is not a thing we need; '+' always separates
  while (start <= text.size()) {
    const size_t plus = text.find('+', start);
    const size_t end = plus == std::string_view::npos ? text.size() : plus;
    parts.push_back(std::string(text.substr(start, end - start)));
    if (plus == std::string_view::npos) break;
    start = plus + 1;
  }
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string m = Lower(parts[i]);
    if (m == "ctrl" || m == "control") chord.ctrl = true;
    else if (m == "shift") chord.shift = true;
    else if (m == "alt") chord.alt = true;
    else return std::nullopt;
  }
  const std::optional<Key> key = ParseKey(parts.back());
  if (!key) return std::nullopt;
  chord.key = *key;
  return chord;
}

void MapImGuiKeys(ImGuiIO& io) {
  io.KeyMap[ImGuiKey_Tab] = static_cast<int>(Key::kTab);
  io.KeyMap[ImGuiKey_LeftArrow] = static_cast<int>(Key::kLeft);
  io.KeyMap[ImGuiKey_RightArrow] = static_cast<int>(Key::kRight);
  io.KeyMap[ImGuiKey_UpArrow] = static_cast<int>(Key::kUp);
  io.KeyMap[ImGuiKey_DownArrow] = static_cast<int>(Key::kDown);
  io.KeyMap[ImGuiKey_PageUp] = static_cast<int>(Key::kPageUp);
  io.KeyMap[ImGuiKey_PageDown] = static_cast<int>(Key::kPageDown);
  io.KeyMap[ImGuiKey_Home] = static_cast<int>(Key::kHome);
  io.KeyMap[ImGuiKey_End] = static_cast<int>(Key::kEnd);
  io.KeyMap[ImGuiKey_Insert] = static_cast<int>(Key::kInsert);
  io.KeyMap[ImGuiKey_Delete] = static_cast<int>(Key::kDelete);
  io.KeyMap[ImGuiKey_Backspace] = static_cast<int>(Key::kBackspace);
  io.KeyMap[ImGuiKey_Space] = static_cast<int>(Key::kSpace);
  io.KeyMap[ImGuiKey_Enter] = static_cast<int>(Key::kEnter);
  io.KeyMap[ImGuiKey_Escape] = static_cast<int>(Key::kEscape);
  io.KeyMap[ImGuiKey_KeyPadEnter] = static_cast<int>(Key::kKeypadEnter);
  io.KeyMap[ImGuiKey_A] = static_cast<int>(Key::kA);
  io.KeyMap[ImGuiKey_C] = static_cast<int>(Key::kC);
  io.KeyMap[ImGuiKey_V] = static_cast<int>(Key::kV);
  io.KeyMap[ImGuiKey_X] = static_cast<int>(Key::kX);
  io.KeyMap[ImGuiKey_Y] = static_cast<int>(Key::kY);
  io.KeyMap[ImGuiKey_Z] = static_cast<int>(Key::kZ);
}

bool ChordPressed(const Chord& chord) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.KeyCtrl != chord.ctrl || io.KeyShift != chord.shift || io.KeyAlt != chord.alt) return false;
  return ImGui::IsKeyPressed(static_cast<int>(chord.key), /*repeat=*/false);
}

}  // namespace hst::ui
