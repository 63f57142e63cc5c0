#include "core/error.h"

#include <cstdio>
#include <cstdlib>

namespace hst::core {

namespace {

// "file:line:column: what", leaving out the parts that are not known
std::string Locate(const std::string& file, long line, long column, const std::string& what) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  if (line > 0 && column > 0) s += ":" + std::to_string(column);
  return s.empty() ? what : s + ": " + what;
}

}  // namespace

InputError::InputError(const std::string& message) : std::runtime_error(message) {}

InputError::InputError(const std::string& file, long line, long column, const std::string& what)
    : std::runtime_error(Locate(file, line, column, what)), file_(file), line_(line), column_(column) {}

void AssertFailed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: internal error: assertion failed: %s\n", file, line, condition);
  std::abort();
}

}  // namespace hst::core
