#include "ctxmap/reasoning/prompt.hpp"

#include <fstream>
#include <sstream>

#include "ctxmap/core/error.hpp"

namespace ctxmap::reasoning {

namespace {

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

std::string movability_alternatives() {
  std::vector<std::string> names;
  for (core::Movability m : kOntologyClasses) names.emplace_back(core::to_string(m));
  return join(names, "|");
}

}  // namespace

std::string describe_ontology(const Ontology& ontology) {
  std::ostringstream out;
  for (core::Movability m : kOntologyClasses) {
    const ClassDefinition& c = ontology.definition(m);
    out << "- " << core::to_string(m) << ": " << c.definition
        << " Examples: " << join(c.examples, ", ") << ".\n";
  }
  if (!ontology.properties.empty()) {
    out << "\nFurther properties to determine:\n";
    for (const Property& p : ontology.properties)
      out << "- " << p.name << ": " << p.description << " One of: " << join(p.values, ", ")
          << ".\n";
  }
  std::string text = out.str();
  if (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

AnswerForm answer_form(std::string_view prompt_name) {
  return prompt_name == "cot" ? AnswerForm::kReasoningFirst : AnswerForm::kAnswerOnly;
}

std::string output_format(const Ontology& ontology, AnswerForm form) {
  // Built by hand rather than dumped from JSON: the placeholders are not valid values, and only
  // the allowed alternatives, never example classes, may appear here.
  std::string out = "{";
  if (form == AnswerForm::kReasoningFirst)
    out += std::string("\"") + kFieldReasoning + "\": \"<your step-by-step reasoning>\", ";
  out += std::string("\"") + kFieldObjectClass + "\": \"<free text noun>\", \"" + kFieldMovability +
         "\": \"" + movability_alternatives() + "\", \"" + kFieldExplanation + "\": \"...\"";
  for (const Property& p : ontology.properties)
    out += ", \"" + p.name + "\": \"" + join(p.values, "|") + "\"";
  return out + "}";
}

nlohmann::ordered_json answer_schema(const Ontology& ontology, AnswerForm form) {
  nlohmann::ordered_json movability_enum = nlohmann::ordered_json::array();
  for (core::Movability m : kOntologyClasses) movability_enum.push_back(core::to_string(m));

  nlohmann::ordered_json properties = nlohmann::ordered_json::object();
  if (form == AnswerForm::kReasoningFirst)
    properties[kFieldReasoning] = {
        {"type", "string"},
        {"description",
         "perception of each view, multi-view aggregation and reasoning, before the answer"}};
  properties[kFieldObjectClass] = {{"type", "string"},
                                   {"description", "the object's class as a free-text noun"}};
  properties[kFieldMovability] = {{"type", "string"}, {"enum", movability_enum}};
  properties[kFieldExplanation] = {{"type", "string"},
                                   {"description", "one or two sentences of justification"}};
  for (const Property& p : ontology.properties)
    properties[p.name] = {{"type", "string"}, {"description", p.description}, {"enum", p.values}};

  nlohmann::ordered_json required = nlohmann::ordered_json::array();
  for (const auto& [key, value] : properties.items()) required.push_back(key);

  return {{"type", "object"},
          {"properties", properties},
          {"required", required},
          {"additionalProperties", false}};
}

std::string render_prompt(const std::string& template_text, const Ontology& ontology,
                          int view_count, AnswerForm form) {
  if (view_count < 1)
    throw core::Error("a query needs at least one view, got " + std::to_string(view_count));
  std::string out;
  out.reserve(template_text.size() * 2);
  std::size_t pos = 0;
  while (true) {
    const std::size_t open = template_text.find("{{", pos);
    if (open == std::string::npos) {
      out.append(template_text, pos, std::string::npos);
      break;
    }
    out.append(template_text, pos, open - pos);
    const std::size_t close = template_text.find("}}", open + 2);
    if (close == std::string::npos)
      throw core::Error("unterminated placeholder '" + template_text.substr(open, 20) + "'",
                        {"", 0, "prompt"});
    const std::string name = template_text.substr(open + 2, close - open - 2);
    if (name == "ontology") {
      out += describe_ontology(ontology);
    } else if (name == "output_format") {
      out += output_format(ontology, form);
    } else if (name == "json_schema") {
      out += answer_schema(ontology, form).dump(2);
    } else if (name == "view_count") {
      out += std::to_string(view_count);
    } else if (name == "views") {
      out +=
          std::to_string(view_count) + (view_count == 1 ? " composite view" : " composite views");
    } else {
      throw core::Error("unknown placeholder '{{" + name +
                            "}}' (known: ontology, output_format, json_schema, view_count, views)",
                        {"", 0, "prompt"});
    }
    pos = close + 2;
  }
  return out;
}

std::string load_prompt_template(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::Error("cannot open prompt template", {path, 0, ""});
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().find("{{ontology}}") == std::string::npos)
    throw core::Error(
        "the prompt template has no {{ontology}} placeholder: the model would not see the "
        "movability classes",
        {path, 0, ""});
  return text.str();
}

}  // namespace ctxmap::reasoning
