#include "ctxmap/reasoning/ontology.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "ctxmap/core/error.hpp"
#include "temp_dir.hpp"

namespace ctxmap::reasoning {
namespace {

// A file in a temp directory (one for the whole test program, removed at exit) holding `text`;
// returns its path.
std::string write_temp(const std::string& name, const std::string& text) {
  static const ctxmap::testing::TempDir dir("reasoning-ontology");
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

const char* kClasses = R"(classes:
  immovable: {definition: Fixed infrastructure., examples: [wall]}
  movable: {definition: Transportable., examples: [box]}
  mobile: {definition: Self-moving., examples: [human]}
)";

// The error for `text` loaded as an ontology file; fails the test when it loads.
core::Error load_error(const std::string& name, const std::string& text) {
  const std::string path = write_temp(name, text);
  try {
    load_ontology(path);
  } catch (const core::Error& e) {
    EXPECT_EQ(e.location().file, path);
    return e;
  }
  ADD_FAILURE() << "expected " << name << " to be rejected";
  return core::Error("");
}

TEST(Ontology, ShippedFileLoads) {
  const Ontology o = load_ontology(std::string(CTXMAP_SOURCE_DIR) + "/prompts/ontology.yaml");
  EXPECT_FALSE(o.classes.immovable.definition.empty());
  EXPECT_FALSE(o.classes.movable.definition.empty());
  EXPECT_FALSE(o.classes.mobile.definition.empty());
  EXPECT_GE(o.classes.immovable.examples.size(), 5u);
  EXPECT_GE(o.classes.movable.examples.size(), 3u);
  EXPECT_GE(o.classes.mobile.examples.size(), 5u);
  EXPECT_TRUE(o.properties.empty()) << "the shipped file activates no extra property";
  EXPECT_EQ(&o.definition(core::Movability::kMobile), &o.classes.mobile);
}

TEST(Ontology, PropertiesLoad) {
  const std::string path = write_temp("props.yaml", std::string(kClasses) + R"(properties:
  - name: functional_state
    description: Whether it is in use.
    values: [in_use, idle, unknown]
)");
  const Ontology o = load_ontology(path);
  ASSERT_EQ(o.properties.size(), 1u);
  EXPECT_EQ(o.properties[0].name, "functional_state");
  EXPECT_EQ(o.properties[0].values, (std::vector<std::string>{"in_use", "idle", "unknown"}));
}

TEST(Ontology, MissingFileNamesTheFile) {
  try {
    load_ontology("/nonexistent/ontology.yaml");
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.location().file, "/nonexistent/ontology.yaml");
  }
}

TEST(Ontology, EmptyFileIsRejected) {
  load_error("empty.yaml", "");
}

TEST(Ontology, MissingClassNamesTheField) {
  const core::Error e = load_error("missing.yaml", R"(classes:
  immovable: {definition: Fixed., examples: [wall]}
  movable: {definition: Transportable., examples: [box]}
)");
  EXPECT_EQ(e.location().field, "classes.mobile");
}

TEST(Ontology, UnknownKeyIsAnError) {
  const core::Error e = load_error("unknown_key.yaml", std::string(kClasses) + "extra: 1\n");
  EXPECT_EQ(e.location().field, "extra");
  EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos);
}

TEST(Ontology, UnknownClassIsAnError) {
  const core::Error e =
      load_error("unknown_class.yaml", std::string(kClasses) + "  semi_mobile: {definition: x}\n");
  EXPECT_EQ(e.location().field, "classes.semi_mobile");
}

TEST(Ontology, EmptyDefinitionNamesTheFieldAndLine) {
  const core::Error e = load_error("empty_def.yaml", R"(classes:
  immovable: {definition: Fixed., examples: [wall]}
  movable: {definition: "  ", examples: [box]}
  mobile: {definition: Self-moving., examples: [human]}
)");
  EXPECT_EQ(e.location().field, "classes.movable.definition");
  EXPECT_EQ(e.location().line, 3);
}

TEST(Ontology, NoExamplesIsAnError) {
  const core::Error e = load_error("no_examples.yaml", R"(classes:
  immovable: {definition: Fixed., examples: []}
  movable: {definition: Transportable., examples: [box]}
  mobile: {definition: Self-moving., examples: [human]}
)");
  EXPECT_EQ(e.location().field, "classes.immovable.examples");
}

TEST(Ontology, ExamplesMustBeAList) {
  const core::Error e = load_error("examples_scalar.yaml", R"(classes:
  immovable: {definition: Fixed., examples: wall}
  movable: {definition: Transportable., examples: [box]}
  mobile: {definition: Self-moving., examples: [human]}
)");
  EXPECT_EQ(e.location().field, "classes.immovable.examples");
}

TEST(Ontology, PropertyErrorsNameTheField) {
  const auto with = [](const std::string& property) {
    return std::string(kClasses) + "properties:\n" + property;
  };
  EXPECT_EQ(load_error("p1.yaml", with("  - {name: Bad-Name, description: d, values: [a]}\n"))
                .location()
                .field,
            "properties[0].name");
  EXPECT_EQ(load_error("p2.yaml", with("  - {name: movability, description: d, values: [a]}\n"))
                .location()
                .field,
            "properties[0].name");
  EXPECT_EQ(load_error("p3.yaml", with("  - {name: s, description: d, values: [a]}\n"
                                       "  - {name: s, description: d, values: [a]}\n"))
                .location()
                .field,
            "properties[1].name");
  EXPECT_EQ(
      load_error("p4.yaml", with("  - {name: s, description: d, values: []}\n")).location().field,
      "properties[0].values");
  EXPECT_EQ(load_error("p5.yaml", with("  - {name: s, description: d, values: [a, a]}\n"))
                .location()
                .field,
            "properties[0].values[1]");
  EXPECT_EQ(load_error("p6.yaml", with("  - {name: s, values: [a]}\n")).location().field,
            "properties[0].description");
  EXPECT_EQ(load_error("p7.yaml", with("  - {name: s, description: d, values: [a], x: 1}\n"))
                .location()
                .field,
            "properties[0].x");
}

TEST(Ontology, SyntaxErrorNamesTheLine) {
  const core::Error e = load_error("syntax.yaml", "classes:\n  immovable: [unclosed\n");
  EXPECT_GT(e.location().line, 0);
}

}  // namespace
}  // namespace ctxmap::reasoning
