#pragma once
// Structured errors: every failure on user data names where it happened (file, line, field), so the
// CLI can print one line a user can act on.

#include <stdexcept>
#include <string>

namespace ctxmap::core {

struct ErrorLocation {
  std::string file;   // empty when not tied to a file
  int line = 0;       // 1-based; 0 = unknown
  std::string field;  // dotted path of the offending field or column, empty when not applicable
};

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message, ErrorLocation location = {});

  const ErrorLocation& location() const { return location_; }
  const std::string& message() const { return message_; }

 private:
  ErrorLocation location_;
  std::string message_;
};

// "file:line: field: message", omitting the parts that are unknown.
std::string format_error(const std::string& message, const ErrorLocation& location);

}  // namespace ctxmap::core
