#pragma once
/// The one exception type of the library. The CLI catches it, prints what() on one line and
/// exits with exit_code(): 1 for usage errors, 2 for everything else.
#include <stdexcept>
#include <string>

namespace vantage {

enum class ErrorCategory {
  kUsage,     ///< a bad option or option combination
  kInput,     ///< a file that exists but whose content is wrong
  kIo,        ///< a file that cannot be opened, read or written
  kInternal,  ///< a library we call failed in a way the input does not explain
};

class Error : public std::runtime_error {
 public:
  /// `file` and `line` name the input that caused the error (empty / 0 when none).
  Error(ErrorCategory category, const std::string& message, std::string file = {}, long line = 0);

  ErrorCategory category() const { return category_; }
  const std::string& file() const { return file_; }
  long line() const { return line_; }
  /// Process exit code a CLI should use for this error.
  int exit_code() const { return category_ == ErrorCategory::kUsage ? 1 : 2; }

 private:
  ErrorCategory category_;
  std::string file_;
  long line_;
};

/// Shorthands that build the message "file:line: message" (or "file: message").
[[noreturn]] void throw_input_error(const std::string& file, long line, const std::string& message);
[[noreturn]] void throw_io_error(const std::string& file, const std::string& message);
[[noreturn]] void throw_usage_error(const std::string& message);

}  // namespace vantage
