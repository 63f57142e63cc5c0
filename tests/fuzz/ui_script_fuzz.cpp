// UI scripts (ui/ui_script.h): any bytes either parse into commands whose arguments fit their
// operation and whose lines lie in the text, or give an InputError naming the file.
#include <algorithm>

#include "tests/fuzz/fuzz_support.h"
#include "ui/ui_script.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hst;
  const std::string_view text = fuzz::AsText(data, size);
  ui::Script script;
  try {
    script = ui::ParseScript(text, fuzz::kSourceName);
  } catch (const core::InputError& e) {
    fuzz::CheckRejection(e);
    return 0;
  }
  const long lines = static_cast<long>(std::count(text.begin(), text.end(), '\n')) + 1;
  int previous_line = 0;
  for (const ui::ScriptCommand& command : script.commands) {
    fuzz::Check(command.line >= 1 && command.line <= lines, "a command's line is outside the text");
    fuzz::Check(command.line > previous_line, "commands are not in line order");
    previous_line = command.line;
    fuzz::Check(command.args.size() <= 3, "a command has more arguments than any operation takes");
  }
  return 0;
}
