#include "ctxmap/reasoning/ontology.hpp"

#include <set>
#include <stdexcept>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/error.hpp"

namespace ctxmap::reasoning {

namespace {

bool is_identifier(const std::string& s) {
  if (s.empty() || !(s[0] >= 'a' && s[0] <= 'z')) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

bool is_blank(const std::string& s) {
  return s.find_first_not_of(" \t\r\n") == std::string::npos;
}

// The reader checks shape and types; these are the rules it cannot express. `node` is the parsed
// document, used only to report lines.
void validate(const Ontology& o, const YAML::Node& node, const std::string& file) {
  const YAML::Node classes = node["classes"];
  for (core::Movability m : kOntologyClasses) {
    const std::string name(core::to_string(m));
    const ClassDefinition& c = o.definition(m);
    const YAML::Node cn = classes[name];
    const std::string path = "classes." + name;
    if (is_blank(c.definition))
      core::YamlReader::fail(cn["definition"], file, path + ".definition", "must not be empty");
    if (c.examples.empty())
      core::YamlReader::fail(cn["examples"], file, path + ".examples", "give at least one example");
    for (std::size_t i = 0; i < c.examples.size(); ++i)
      if (is_blank(c.examples[i]))
        core::YamlReader::fail(cn["examples"][i], file,
                               path + ".examples[" + std::to_string(i) + "]", "must not be empty");
  }

  const std::set<std::string> reserved = {kFieldObjectClass, kFieldMovability, kFieldExplanation};
  std::set<std::string> names;
  for (std::size_t i = 0; i < o.properties.size(); ++i) {
    const Property& p = o.properties[i];
    const YAML::Node pn = node["properties"][i];
    const std::string path = "properties[" + std::to_string(i) + "]";
    // The name becomes a JSON key in the answer and the schema, so keep it a plain identifier.
    if (!is_identifier(p.name))
      core::YamlReader::fail(pn["name"], file, path + ".name",
                             "'" + p.name +
                                 "' must be lowercase letters, digits and '_', "
                                 "starting with a letter");
    if (reserved.count(p.name))
      core::YamlReader::fail(pn["name"], file, path + ".name",
                             "'" + p.name + "' is a built-in answer field");
    if (!names.insert(p.name).second)
      core::YamlReader::fail(pn["name"], file, path + ".name", "'" + p.name + "' is defined twice");
    if (is_blank(p.description))
      core::YamlReader::fail(pn["description"], file, path + ".description", "must not be empty");
    if (p.values.empty())
      core::YamlReader::fail(pn["values"], file, path + ".values", "give at least one value");
    std::set<std::string> values;
    for (std::size_t j = 0; j < p.values.size(); ++j) {
      const std::string vpath = path + ".values[" + std::to_string(j) + "]";
      if (is_blank(p.values[j]))
        core::YamlReader::fail(pn["values"][j], file, vpath, "must not be empty");
      if (!values.insert(p.values[j]).second)
        core::YamlReader::fail(pn["values"][j], file, vpath,
                               "'" + p.values[j] + "' is listed twice");
    }
  }
}

}  // namespace

const ClassDefinition& Ontology::definition(core::Movability m) const {
  switch (m) {
    case core::Movability::kImmovable:
      return classes.immovable;
    case core::Movability::kMovable:
      return classes.movable;
    case core::Movability::kMobile:
      return classes.mobile;
    case core::Movability::kUnknown:
      break;
  }
  throw std::logic_error("the ontology has no definition for movability 'unknown'");
}

Ontology load_ontology(const std::string& path) {
  const YAML::Node node = core::load_yaml_file(path);
  if (!node || node.IsNull()) throw core::Error("the ontology file is empty", {path, 0, ""});
  Ontology o;
  core::read_yaml(node, o, path);
  validate(o, node, path);
  return o;
}

}  // namespace ctxmap::reasoning
