#include "ctxmap/core/semantics.hpp"

#include <algorithm>
#include <cctype>

namespace ctxmap::core {

std::string_view to_string(Movability m) {
  switch (m) {
    case Movability::kImmovable:
      return "immovable";
    case Movability::kMovable:
      return "movable";
    case Movability::kMobile:
      return "mobile";
    case Movability::kUnknown:
      break;
  }
  return "unknown";
}

std::optional<Movability> parse_movability(std::string_view text) {
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (Movability m :
       {Movability::kUnknown, Movability::kImmovable, Movability::kMovable, Movability::kMobile})
    if (lower == to_string(m)) return m;
  return std::nullopt;
}

std::string normalize_class(std::string_view name) {
  std::string out;
  out.reserve(name.size());
  bool gap = false;
  for (const char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isspace(c) || c == '_' || c == '-') {
      gap = true;
      continue;
    }
    if (gap && !out.empty()) out += ' ';
    gap = false;
    out += static_cast<char>(std::tolower(c));
  }
  return out;
}

}  // namespace ctxmap::core
