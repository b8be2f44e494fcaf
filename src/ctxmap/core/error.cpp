#include "ctxmap/core/error.hpp"

namespace ctxmap::core {

std::string format_error(const std::string& message, const ErrorLocation& location) {
  std::string out;
  if (!location.file.empty()) {
    out += location.file;
    if (location.line > 0) out += ":" + std::to_string(location.line);
    out += ": ";
  }
  if (!location.field.empty()) out += location.field + ": ";
  return out + message;
}

Error::Error(const std::string& message, ErrorLocation location)
    : std::runtime_error(format_error(message, location)),
      location_(std::move(location)),
      message_(message) {}

}  // namespace ctxmap::core
