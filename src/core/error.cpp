#include "vantage/core/error.hpp"

namespace vantage {
namespace {
std::string located(const std::string& file, long line, const std::string& message) {
  if (file.empty()) return message;
  if (line > 0) return file + ":" + std::to_string(line) + ": " + message;
  return file + ": " + message;
}
}  // namespace

Error::Error(ErrorCategory category, const std::string& message, std::string file, long line)
    : std::runtime_error(message), category_(category), file_(std::move(file)), line_(line) {}

void throw_input_error(const std::string& file, long line, const std::string& message) {
  throw Error(ErrorCategory::kInput, located(file, line, message), file, line);
}

void throw_io_error(const std::string& file, const std::string& message) {
  throw Error(ErrorCategory::kIo, located(file, 0, message), file, 0);
}

void throw_usage_error(const std::string& message) { throw Error(ErrorCategory::kUsage, message); }

}  // namespace vantage
