#pragma once
// Prompt templates (prompts/*.txt) rendered with the ontology, and the JSON Schema of the answer
// they ask for.
//
// Placeholders a template may use:
//   {{ontology}}       the movability classes with definitions and examples, and extra properties
//   {{output_format}}  the JSON answer format, one line, without class examples
//   {{json_schema}}    the answer's JSON Schema (pretty-printed)
//   {{view_count}}     the number of composite views in the query
//   {{views}}          "1 composite view" or "N composite views"

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "ctxmap/reasoning/ontology.hpp"

namespace ctxmap::reasoning {

// What the answer object holds. A chain-of-thought prompt asks the model to reason before it
// answers; under JSON-only output (structured output) the reasoning can only be written into the
// answer itself, so that form puts a `reasoning` string first, before the fields it informs.
enum class AnswerForm { kAnswerOnly, kReasoningFirst };

// cot: kReasoningFirst; every other prompt: kAnswerOnly.
AnswerForm answer_form(std::string_view prompt_name);

inline constexpr const char* kFieldReasoning = "reasoning";

// Throws core::Error (naming the placeholder) on an unknown or unterminated placeholder, since a
// typo would otherwise reach the model verbatim, and on view_count < 1.
std::string render_prompt(const std::string& template_text, const Ontology& ontology,
                          int view_count, AnswerForm form = AnswerForm::kAnswerOnly);

// The {{ontology}} text.
std::string describe_ontology(const Ontology& ontology);

// The {{output_format}} text: {"object_class": "<free text noun>", "movability":
// "immovable|movable|mobile", "short_explanation": "...", <one field per property>}, with
// "reasoning": "..." first for kReasoningFirst.
std::string output_format(const Ontology& ontology, AnswerForm form = AnswerForm::kAnswerOnly);

// A JSON Schema for OpenAI's response_format json_schema in strict mode: every field required,
// additionalProperties false, movability and property values as enums. Ordered, because
// constrained decoders emit fields in schema order and the class should come before the
// movability it informs (and the reasoning, for kReasoningFirst, before both).
nlohmann::ordered_json answer_schema(const Ontology& ontology,
                                     AnswerForm form = AnswerForm::kAnswerOnly);

// Reads a template file; throws core::Error naming the file when it cannot be read or lacks the
// {{ontology}} placeholder (without it the model would never see the class definitions).
std::string load_prompt_template(const std::string& path);

}  // namespace ctxmap::reasoning
