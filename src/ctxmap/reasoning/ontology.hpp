#pragma once
// The movability ontology the VLM is given, read from a user-editable YAML file
// (prompts/ontology.yaml), plus any further contextual properties users define there.

#include <string>
#include <vector>

#include "ctxmap/core/semantics.hpp"

namespace ctxmap::reasoning {

struct ClassDefinition {
  std::string definition;
  std::vector<std::string> examples;
};

template <class V>
void visit_fields(V& v, ClassDefinition& c) {
  v.required("definition", c.definition, "what makes an object belong to this class");
  v.required("examples", c.examples, "typical objects of this class, shown to the model");
}

// The three classes are fixed because the map, fusion and evaluation are built on them; only their
// wording is editable.
struct MovabilityClasses {
  ClassDefinition immovable;
  ClassDefinition movable;
  ClassDefinition mobile;
};

template <class V>
void visit_fields(V& v, MovabilityClasses& c) {
  v.required("immovable", c.immovable, "fixed infrastructure");
  v.required("movable", c.movable, "transportable, no own mobility");
  v.required("mobile", c.mobile, "self-moving or on a carrier");
}

// A further contextual property (e.g. functional state): one more answer field whose value is one
// of `values`.
struct Property {
  std::string name;
  std::string description;
  std::vector<std::string> values;
};

template <class V>
void visit_fields(V& v, Property& p) {
  v.required("name", p.name, "answer field name: lowercase letters, digits and '_'");
  v.required("description", p.description, "what the property means, shown to the model");
  v.required("values", p.values, "the allowed values");
}

struct Ontology {
  MovabilityClasses classes;
  std::vector<Property> properties;

  // kUnknown has no definition; asking for it is a programming error (throws std::logic_error).
  const ClassDefinition& definition(core::Movability m) const;
};

template <class V>
void visit_fields(V& v, Ontology& o) {
  v.required("classes", o.classes, "the movability classes");
  v.list("properties", o.properties, "further contextual properties");
}

// The classes in the order prompts and schemas list them.
inline constexpr core::Movability kOntologyClasses[] = {
    core::Movability::kImmovable, core::Movability::kMovable, core::Movability::kMobile};

// The answer fields every prompt asks for; property names must not collide with them.
inline constexpr const char* kFieldObjectClass = "object_class";
inline constexpr const char* kFieldMovability = "movability";
inline constexpr const char* kFieldExplanation = "short_explanation";

// Throws core::Error naming file, line and field on a missing, malformed or inconsistent file.
Ontology load_ontology(const std::string& path);

}  // namespace ctxmap::reasoning
