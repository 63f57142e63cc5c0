// Drives the real UI the way a user would: clicks, drags, wheel, keys and typing on widgets found
// by automation name (test_hooks.h), one frame at a time with a fixed time step. The same driver
// runs `skilltrainer-cli ui --script`, `skilltrainer --script` and the UI tests; only the frame
// function differs (headless GL, a window, or no renderer at all).
//
// ImGui 1.86 input is state-based, so every gesture is a short sequence of frames:
//   click        move onto the item (n), press (n+1), release (n+2: Button() returns true), one more
//                frame so the result is drawn
//   double-click move, press, release, press (the double click), release, one more frame
//   drag         move, press, N frames moving with the button held, release
//   key          down for one frame, up in the next
// Double-click detection is reset before each press so separate clicks never merge.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "ui/input.h"
#include "ui/keys.h"
#include "ui/test_hooks.h"

namespace hst::ui {

class App;

// a widget was not there, not visible, or an expectation failed; the message says which
class DriverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// runs one frame of the host with the given input (ApplyInput + App::Frame + rendering)
using FrameFn = std::function<void(const FrameInput& input, double dt_s)>;

class Driver {
 public:
  // installs its registry in app; frame runs one host frame
  Driver(App& app, FrameFn frame, double dt_s = 1.0 / 60.0);
  ~Driver();
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;

  void Frames(int n);
  // whole frames covering s seconds of simulated time
  void Seconds(double s);
  // run frames until two in a row produce identical draw data (at most max_frames); returns the
  // number of frames run. Parks the mouse away first so no hover or tooltip stays on screen.
  int Settle(int max_frames = 10);
  // park the pointer outside the window
  void MoveAway();

  void Click(std::string_view name, int button = 0);
  void DoubleClick(std::string_view name);
  void Hover(std::string_view name);
  void Drag(std::string_view name, ImVec2 delta_px, int steps = 10);
  void Scroll(std::string_view name, float wheel_steps);
  void Press(const Chord& chord);
  // characters into the focused text field in one frame (then press Enter to commit)
  void Type(std::string_view text);

  // the item as of the last frame; throws DriverError naming similar items when it is missing
  const ExposedItem& Item(std::string_view name) const;
  bool Exists(std::string_view name) const { return registry_.Find(name) != nullptr; }
  const WidgetRegistry& registry() const { return registry_; }
  App& app() { return app_; }
  long frames_run() const { return frames_run_; }
  double dt_s() const { return dt_s_; }

 private:
  void Step();                                    // one frame with input_, then clear one-shot input
  const ExposedItem& Target(std::string_view name);  // visible, enabled item, waiting a few frames
  void ResetDoubleClick();

  App& app_;
  FrameFn frame_;
  double dt_s_;
  WidgetRegistry registry_;
  FrameInput input_;
  long frames_run_ = 0;
};

// a hash of the current ImGui draw data (vertices, indices, commands): equal hashes, equal pixels
std::uint64_t DrawDataHash();

}  // namespace hst::ui
