// Running UI scripts through ui::Driver (the parser is ui_script_parse.cpp).
#include "ui/ui_script.h"

#include <charconv>
#include <cmath>

#include "core/error.h"
#include "ui/app.h"
#include "ui/ui_driver.h"

namespace hst::ui {

namespace {

double Number(const std::string& s) {
  // ParseScript has checked that it is one
  double v = 0;
  std::from_chars(s.data(), s.data() + s.size(), v);
  return v;
}

// an expectation, checked against the last frame
void Expect(const ScriptCommand& c, Driver& d) {
  const std::string& what = c.args[0];
  if (what == "state") {
    const std::string got = *StateValue(d.app().state(), c.args[1]);
    if (got != c.args[2])
      throw DriverError("expected state " + c.args[1] + " = \"" + c.args[2] + "\", got \"" + got + "\"");
    return;
  }
  const std::string& name = c.args[1];
  const ExposedItem* item = d.registry().Find(name);
  if (what == "absent") {
    if (item) throw DriverError("expected no widget \"" + name + "\", but it is there");
    return;
  }
  if (what == "hidden") {
    if (item && item->visible) throw DriverError("expected \"" + name + "\" to be hidden, but it is visible");
    return;
  }
  const ExposedItem& it = d.Item(name);  // throws when missing
  if (what == "visible" && !it.visible) throw DriverError("expected \"" + name + "\" to be visible");
  if (what == "enabled" && it.disabled) throw DriverError("expected \"" + name + "\" to be enabled");
  if (what == "disabled" && !it.disabled) throw DriverError("expected \"" + name + "\" to be disabled");
}

// run frames until a state value is reached (a recording collected, a fit finished), at most the
// given simulated seconds (default 120)
void WaitUntil(const ScriptCommand& c, Driver& d) {
  const double limit_s = c.args.size() == 3 ? Number(c.args[2]) : 120.0;
  const long max_frames = static_cast<long>(std::ceil(limit_s / d.dt_s()));
  for (long i = 0;; ++i) {
    const std::string got = *StateValue(d.app().state(), c.args[0]);
    if (got == c.args[1]) return;
    if (i >= max_frames)
      throw DriverError("state " + c.args[0] + " did not become \"" + c.args[1] + "\" within " +
                        std::to_string(limit_s).substr(0, 5) + " s (it is \"" + got + "\")");
    d.Frames(1);
  }
}

}  // namespace

ScriptReport RunScript(const Script& script, Driver& d,
                       const std::function<std::string(const std::string& name)>& screenshot) {
  ScriptReport report;
  const long start_frames = d.frames_run();
  for (const ScriptCommand& c : script.commands) {
    try {
      switch (c.op) {
        case ScriptOp::kScreen: d.Click("nav." + c.args[0]); break;
        case ScriptOp::kClick:
          d.Click(c.args[0], c.args.size() < 2 || c.args[1] == "left" ? 0 : c.args[1] == "right" ? 1 : 2);
          break;
        case ScriptOp::kDoubleClick: d.DoubleClick(c.args[0]); break;
        case ScriptOp::kHover: d.Hover(c.args[0]); break;
        case ScriptOp::kDrag:
          d.Drag(c.args[0], ImVec2(static_cast<float>(Number(c.args[1])), static_cast<float>(Number(c.args[2]))));
          break;
        case ScriptOp::kScroll: d.Scroll(c.args[0], static_cast<float>(Number(c.args[1]))); break;
        case ScriptOp::kKey: d.Press(*ParseChord(c.args[0])); break;
        case ScriptOp::kType: d.Type(c.args[0]); break;
        case ScriptOp::kFrames: d.Frames(static_cast<int>(Number(c.args[0]))); break;
        case ScriptOp::kSeconds: d.Seconds(Number(c.args[0])); break;
        case ScriptOp::kSettle: d.Settle(); break;
        case ScriptOp::kMoveAway: d.MoveAway(); break;
        case ScriptOp::kScreenshot:
          if (!screenshot) throw DriverError("this runner cannot take screenshots");
          report.screenshots.push_back(screenshot(c.args[0]));
          break;
        case ScriptOp::kExpect: Expect(c, d); break;
        case ScriptOp::kWaitUntil: WaitUntil(c, d); break;
      }
    } catch (const DriverError& e) {
      throw ScriptFailure(script.file + ":" + std::to_string(c.line) + ": " + e.what());
    }
    ++report.commands;
  }
  report.frames = d.frames_run() - start_frames;
  return report;
}

}  // namespace hst::ui
