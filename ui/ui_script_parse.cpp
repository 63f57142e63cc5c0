// Parsing UI scripts (ui/ui_script.h): words, commands and their arguments, checked before any
// frame is run so a typo fails at once with the file, line and column. Kept apart from the runner
// so the parser builds and is fuzzed without the UI (tests/fuzz/ui_script_fuzz.cpp).
#include <cctype>
#include <charconv>
#include <cmath>

#include "core/atomic_file.h"
#include "core/error.h"
#include "ui/app_state.h"
#include "ui/keys.h"
#include "ui/ui_script.h"

namespace hst::ui {

namespace {

constexpr std::size_t kMaxScriptBytes = 4u << 20;  // hand-written scripts are a few KB

struct OpName {
  const char* name;
  ScriptOp op;
  int min_args, max_args;
};

constexpr OpName kOps[] = {
    {"screen", ScriptOp::kScreen, 1, 1},         {"click", ScriptOp::kClick, 1, 2},
    {"double-click", ScriptOp::kDoubleClick, 1, 1}, {"hover", ScriptOp::kHover, 1, 1},
    {"drag", ScriptOp::kDrag, 3, 3},             {"scroll", ScriptOp::kScroll, 2, 2},
    {"key", ScriptOp::kKey, 1, 1},               {"type", ScriptOp::kType, 1, 1},
    {"frames", ScriptOp::kFrames, 1, 1},         {"seconds", ScriptOp::kSeconds, 1, 1},
    {"settle", ScriptOp::kSettle, 0, 0},         {"move-away", ScriptOp::kMoveAway, 0, 0},
    {"screenshot", ScriptOp::kScreenshot, 1, 1}, {"expect", ScriptOp::kExpect, 2, 3},
    {"wait-until", ScriptOp::kWaitUntil, 2, 3},
};

struct Word {
  std::string text;
  int column;  // 1-based
};

// split a line into words; double quotes group, \" and \\ escape inside them; # starts a comment
std::vector<Word> Words(std::string_view line, const std::string& file, int line_no) {
  std::vector<Word> words;
  size_t i = 0;
  while (i < line.size()) {
    if (std::isspace(static_cast<unsigned char>(line[i]))) {
      ++i;
      continue;
    }
    if (line[i] == '#') break;
    Word w;
    w.column = static_cast<int>(i) + 1;
    if (line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < line.size()) {
        const char c = line[i++];
        if (c == '"') {
          closed = true;
          break;
        }
        if (c == '\\' && i < line.size()) {
          const char e = line[i++];
          if (e != '"' && e != '\\')
            throw core::InputError(file, line_no, static_cast<long>(i) - 1, std::string("unknown escape \\") + e);
          w.text += e;
        } else {
          w.text += c;
        }
      }
      if (!closed) throw core::InputError(file, line_no, w.column, "unterminated quoted string");
    } else {
      while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) w.text += line[i++];
    }
    words.push_back(std::move(w));
  }
  return words;
}

bool ParseNumber(const std::string& s, double* out) {
  const char* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, *out);
  return ec == std::errc() && p == end;
}

void CheckArgs(const ScriptCommand& c, const std::vector<Word>& words, const std::string& file) {
  const auto fail = [&](size_t word, const std::string& what) {
    throw core::InputError(file, c.line, words[word].column, what);
  };
  double v = 0;
  switch (c.op) {
    case ScriptOp::kScreen:
      if (!ParseScreen(c.args[0])) fail(1, "unknown screen \"" + c.args[0] + "\" (teacher, trainee, device, handspin, gallery)");
      break;
    case ScriptOp::kClick:
      if (c.args.size() == 2 && c.args[1] != "left" && c.args[1] != "right" && c.args[1] != "middle")
        fail(2, "mouse button must be left, right or middle");
      break;
    case ScriptOp::kDrag:
      if (!ParseNumber(c.args[1], &v)) fail(2, "drag needs a number of pixels for dx");
      if (!ParseNumber(c.args[2], &v)) fail(3, "drag needs a number of pixels for dy");
      break;
    case ScriptOp::kScroll:
      if (!ParseNumber(c.args[1], &v)) fail(2, "scroll needs a number of wheel steps");
      break;
    case ScriptOp::kKey:
      if (!ParseChord(c.args[0])) fail(1, "unknown key \"" + c.args[0] + "\" (e.g. F5, Escape, Enter, ctrl+q)");
      break;
    case ScriptOp::kFrames:
      if (!ParseNumber(c.args[0], &v) || v < 0 || v > 100000 || v != std::floor(v))
        fail(1, "frames needs a whole number 0..100000");
      break;
    case ScriptOp::kSeconds:
      if (!ParseNumber(c.args[0], &v) || v < 0 || v > 3600) fail(1, "seconds needs a number 0..3600");
      break;
    case ScriptOp::kWaitUntil:
      if (!StateValue(AppState{}, c.args[0])) {
        std::string keys;
        for (const std::string& k : StateKeys()) keys += (keys.empty() ? "" : ", ") + k;
        fail(1, "unknown state key \"" + c.args[0] + "\" (" + keys + ")");
      }
      if (c.args.size() == 3 && (!ParseNumber(c.args[2], &v) || v <= 0 || v > 3600))
        fail(3, "wait-until's limit is a number of seconds 0..3600");
      break;
    case ScriptOp::kScreenshot:
      for (char ch : c.args[0])
        if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '-' && ch != '.')
          fail(1, "screenshot names use letters, digits, _ . - only (it becomes a file name)");
      if (c.args[0].empty() || c.args[0][0] == '.') fail(1, "screenshot names must not start with a dot");
      break;
    case ScriptOp::kExpect: {
      const std::string& what = c.args[0];
      if (what == "state") {
        if (c.args.size() != 3) fail(1, "expect state needs a key and a value");
        if (!StateValue(AppState{}, c.args[1])) {
          std::string keys;
          for (const std::string& k : StateKeys()) keys += (keys.empty() ? "" : ", ") + k;
          fail(2, "unknown state key \"" + c.args[1] + "\" (" + keys + ")");
        }
      } else if (what == "visible" || what == "hidden" || what == "enabled" || what == "disabled" ||
                 what == "exists" || what == "absent") {
        if (c.args.size() != 2) fail(1, "expect " + what + " needs one widget name");
      } else {
        fail(1, "expect what? (visible, hidden, enabled, disabled, exists, absent, state)");
      }
      break;
    }
    default: break;
  }
}

}  // namespace

Script ParseScript(std::string_view text, const std::string& file) {
  Script script;
  script.file = file;
  int line_no = 0;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t nl = text.find('\n', start);
    std::string_view line = text.substr(start, nl == std::string_view::npos ? std::string_view::npos : nl - start);
    start = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::vector<Word> words = Words(line, file, line_no);
    if (words.empty()) continue;
    const OpName* op = nullptr;
    for (const OpName& o : kOps)
      if (words[0].text == o.name) op = &o;
    if (!op) throw core::InputError(file, line_no, words[0].column, "unknown command \"" + words[0].text + "\"");
    const int n = static_cast<int>(words.size()) - 1;
    if (n < op->min_args || n > op->max_args)
      throw core::InputError(file, line_no, words[0].column,
                             std::string(op->name) + " takes " + std::to_string(op->min_args) +
                                 (op->max_args != op->min_args ? ".." + std::to_string(op->max_args) : "") +
                                 " argument(s), got " + std::to_string(n));
    ScriptCommand c{op->op, {}, line_no};
    for (size_t i = 1; i < words.size(); ++i) c.args.push_back(words[i].text);
    CheckArgs(c, words, file);
    script.commands.push_back(std::move(c));
  }
  return script;
}

Script LoadScript(const std::string& path) { return ParseScript(core::ReadFileLimited(path, kMaxScriptBytes), path); }

}  // namespace hst::ui
