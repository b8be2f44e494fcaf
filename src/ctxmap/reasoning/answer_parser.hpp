#pragma once
// Turns a VLM's raw reply into answer fields. Models wrap JSON in prose, code fences or several
// drafts, so the parser searches for the answer object instead of parsing the whole reply, and it
// never throws: an unusable reply becomes an `unknown` answer that says why.

#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "ctxmap/core/semantics.hpp"
#include "ctxmap/reasoning/ontology.hpp"

namespace ctxmap::reasoning {

enum class AnswerStatus { kOk, kUnknown };

// The value of an ontology property the reply gives no valid value for.
inline constexpr std::string_view kUnknownValue = "unknown";

std::string_view to_string(AnswerStatus s);

struct ParsedAnswer {
  std::string object_class{core::kUnknownClass};
  core::Movability movability = core::Movability::kUnknown;
  std::string explanation;
  // One entry per ontology property, "unknown" where the reply lacks a valid value.
  std::map<std::string, std::string> properties;
  AnswerStatus status = AnswerStatus::kUnknown;
  // Why the answer is unknown, or notes on an ok answer (e.g. an invalid property value); empty
  // when there is nothing to say.
  std::string reason;
};

// The last complete top-level JSON object in `raw` that holds object_class and movability decides.
// object_class and a valid movability are required for status ok; short_explanation and the extra
// properties are optional.
ParsedAnswer parse_answer(const std::string& raw, const Ontology& ontology);

// Case, whitespace, '-'/'_' and common synonyms ("static", "portable", "dynamic", ...); nullopt for
// anything else, "unknown" included.
std::optional<core::Movability> normalize_movability(std::string_view text);

}  // namespace ctxmap::reasoning
