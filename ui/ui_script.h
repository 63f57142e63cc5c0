// UI scripts: a line-based text format that drives the real UI through ui::Driver. Used by
// `skilltrainer-cli ui --script FILE --out DIR`, `skilltrainer --script FILE` and the tests.
//
//   # a comment; blank lines are ignored; "quoted strings" take \" and \\ escapes
//   screen gallery                 switch screens like a user (clicks nav.gallery)
//   click gallery.show_band        click a widget by automation name (optionally: right, middle)
//   double-click gallery.scene
//   hover gallery.xyz
//   drag gallery.scene 120 -40     press on the widget, move by (dx, dy) pixels, release
//   scroll gallery.scene 2         wheel steps over the widget (+ = zoom in)
//   key F5                         a key or chord: Escape, Enter, ctrl+q, shift+Tab, F1..F12, A..Z
//   type "-12.5"                   characters into the focused field
//   frames 30                      run frames (fixed 1/60 s)
//   seconds 1.5                    run frames covering simulated seconds
//   settle                         until two frames draw the same (at most 10), pointer parked
//   move-away                      park the pointer outside the window
//   screenshot gallery_plots       write OUT/gallery_plots.png (name: letters, digits, _ . -)
//   expect visible NAME            also: hidden, enabled, disabled, exists, absent
//   expect state screen gallery    a value of the app state (see StateKeys())
//   wait-until teacher.fit done 60 run frames until a state value is reached (limit: simulated s)
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hst::ui {

class Driver;

enum class ScriptOp {
  kScreen, kClick, kDoubleClick, kHover, kDrag, kScroll, kKey, kType,
  kFrames, kSeconds, kSettle, kMoveAway, kScreenshot, kExpect, kWaitUntil,
};

// clang-format off
struct ScriptCommand {
  ScriptOp op;
  std::vector<std::string> args;             // the words after the command, quotes removed
  int line = 0;                              // 1-based line in the script file
};

struct Script {
  std::string file;                          // where it came from, for messages
  std::vector<ScriptCommand> commands;
};

struct ScriptReport {
  int commands = 0;                          // commands run
  long frames = 0;                           // frames run
  std::vector<std::string> screenshots;      // paths written, in order
};
// clang-format on

// an expectation did not hold or a widget could not be used; "file:line: what"
class ScriptFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// parse a script; syntax errors throw core::InputError with the file, line and column
Script ParseScript(std::string_view text, const std::string& file);
Script LoadScript(const std::string& path);

// run every command; `screenshot(name)` writes one image and returns its path (or throws)
ScriptReport RunScript(const Script& script, Driver& driver,
                       const std::function<std::string(const std::string& name)>& screenshot);

}  // namespace hst::ui
