#pragma once
// The movability ontology of the contextual semantic map.

#include <optional>
#include <string>
#include <string_view>

namespace ctxmap::core {

// The class name of an object no one could name: the VLM's fallback answer, and the class of map
// points whose object has no usable answer.
inline constexpr std::string_view kUnknownClass = "unknown";

enum class Movability { kUnknown = 0, kImmovable = 1, kMovable = 2, kMobile = 3 };

std::string_view to_string(Movability m);
// Accepts the canonical names in any case; nullopt otherwise.
std::optional<Movability> parse_movability(std::string_view text);

// Lower case, surrounding blanks dropped, and each run of blanks, underscores and hyphens turned
// into one space: "  Pallet_Jack " and "pallet-jack" become "pallet jack". Class names are
// compared in this form everywhere (fusion's merge by name, the metrics, the VLM stand-ins).
std::string normalize_class(std::string_view name);

}  // namespace ctxmap::core
