#include "ui/input.h"

#include <cstring>

namespace hst::ui {

void ApplyInput(ImGuiIO& io, const FrameInput& input) {
  io.MousePos = input.mouse_px;
  for (int b = 0; b < 3; ++b) io.MouseDown[b] = input.mouse_down[b];
  io.MouseDown[3] = io.MouseDown[4] = false;
  io.MouseWheel = input.wheel;
  io.MouseWheelH = 0.0f;
  // the whole key state: a key not listed is up, whatever the window system says
  std::memset(io.KeysDown, 0, sizeof io.KeysDown);
  for (Key k : input.keys_down) {
    const int i = static_cast<int>(k);
    if (i >= 0 && i < static_cast<int>(sizeof io.KeysDown)) io.KeysDown[i] = true;
  }
  io.KeyCtrl = input.ctrl;
  io.KeyShift = input.shift;
  io.KeyAlt = input.alt;
  io.KeySuper = false;
  io.KeysDown[static_cast<int>(Key::kLeftCtrl)] = input.ctrl;
  io.KeysDown[static_cast<int>(Key::kLeftShift)] = input.shift;
  io.KeysDown[static_cast<int>(Key::kLeftAlt)] = input.alt;
  io.ClearInputCharacters();
  if (!input.text.empty()) io.AddInputCharactersUTF8(input.text.c_str());
}

}  // namespace hst::ui
