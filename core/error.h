// Errors of the learning core.
//
// Three kinds of failure, three mechanisms (see README "Errors"):
//   - programmer error: HST_ASSERT(cond && "what to fix"), always armed
//   - bad input (a file, a model, a user value): throw InputError, caught at the CLI/UI boundary
//   - device faults: status flags in the servo loop's snapshot (devices/), never exceptions
#pragma once

#include <stdexcept>
#include <string>

namespace hst::core {

// bad input from outside the program; the message names the file, line and column when known
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message);
  InputError(const std::string& file, long line, long column, const std::string& what);

  const std::string& file() const { return file_; }
  long line() const { return line_; }      // 1-based, 0 when not applicable
  long column() const { return column_; }  // 1-based, 0 when not applicable

 private:
  std::string file_;
  long line_ = 0;
  long column_ = 0;
};

// an assumption of the code itself failed; prints the condition and aborts
[[noreturn]] void AssertFailed(const char* condition, const char* file, int line);

}  // namespace hst::core

// always armed, also in release builds: a learning result built on a broken invariant is worse
// than a crash with a message
#define HST_ASSERT(cond) \
  ((cond) ? static_cast<void>(0) : ::hst::core::AssertFailed(#cond, __FILE__, __LINE__))
