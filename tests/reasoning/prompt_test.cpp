#include "ctxmap/reasoning/prompt.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "ctxmap/core/error.hpp"

namespace ctxmap::reasoning {
namespace {

const std::string kSource = CTXMAP_SOURCE_DIR;

Ontology shipped() {
  return load_ontology(kSource + "/prompts/ontology.yaml");
}

Ontology with_functional_state() {
  Ontology o = shipped();
  o.properties.push_back(
      {"functional_state", "Whether the object is in use.", {"in_use", "idle", "unknown"}});
  return o;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The text after the last "# Output format" heading.
std::string output_section(const std::string& prompt) {
  const std::size_t at = prompt.rfind("# Output format");
  return at == std::string::npos ? "" : prompt.substr(at);
}

class ShippedPrompt : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedPrompt, RendersWithEveryPlaceholderReplaced) {
  const Ontology o = with_functional_state();
  const std::string text = load_prompt_template(kSource + "/prompts/" + GetParam());
  const std::string prompt = render_prompt(text, o, 3);
  EXPECT_FALSE(contains(prompt, "{{")) << prompt;
  EXPECT_FALSE(contains(prompt, "}}")) << prompt;
  EXPECT_TRUE(contains(prompt, "3 composite views"));
  EXPECT_TRUE(contains(prompt, "intralogistics"));
  EXPECT_TRUE(contains(prompt, "semi-transparent green"));
  EXPECT_TRUE(contains(prompt, "close-up"));
  for (core::Movability m : kOntologyClasses) {
    const std::string name(core::to_string(m));
    EXPECT_TRUE(contains(prompt, "- " + name + ": " + o.definition(m).definition)) << name;
    for (const std::string& example : o.definition(m).examples)
      EXPECT_TRUE(contains(prompt, example)) << example;
  }
  EXPECT_TRUE(contains(prompt, "functional_state"));
  EXPECT_TRUE(contains(render_prompt(text, o, 1), "1 composite view "));
}

TEST_P(ShippedPrompt, OutputFormatHasNoClassExamples) {
  const Ontology o = with_functional_state();
  // The form the stage renders each prompt with (cot_json.txt for prompt: cot).
  const AnswerForm form = answer_form(std::string(GetParam()).substr(0, 3));
  const std::string section = output_section(
      render_prompt(load_prompt_template(kSource + "/prompts/" + GetParam()), o, 2, form));
  ASSERT_FALSE(section.empty());
  EXPECT_TRUE(contains(section, output_format(o, form)));
  for (core::Movability m : kOntologyClasses)
    for (const std::string& example : o.definition(m).examples)
      EXPECT_FALSE(contains(section, example)) << example;
  for (const char* word : {"pallet", "shelf", "rack", "forklift", "box", "human", "AMR"})
    EXPECT_FALSE(contains(section, word)) << word;
}

INSTANTIATE_TEST_SUITE_P(Files, ShippedPrompt,
                         ::testing::Values("direct_json.txt", "cot_json.txt"));

TEST(Prompt, CotAsksForTheReasoningSteps) {
  const std::string prompt =
      render_prompt(load_prompt_template(kSource + "/prompts/cot_json.txt"), shipped(), 2);
  const std::size_t perception = prompt.find("Perception");
  const std::size_t aggregation = prompt.find("Multi-view aggregation");
  const std::size_t reasoning = prompt.find("Reasoning:");
  const std::size_t format = prompt.find("# Output format");
  ASSERT_NE(perception, std::string::npos);
  ASSERT_NE(aggregation, std::string::npos);
  ASSERT_NE(reasoning, std::string::npos);
  EXPECT_LT(perception, aggregation);
  EXPECT_LT(aggregation, reasoning);
  EXPECT_LT(reasoning, format);
}

TEST(Prompt, OutputFormatLine) {
  EXPECT_EQ(output_format(shipped()),
            R"({"object_class": "<free text noun>", "movability": "immovable|movable|mobile", )"
            R"("short_explanation": "..."})");
  EXPECT_TRUE(contains(output_format(with_functional_state()),
                       R"("functional_state": "in_use|idle|unknown"})"));
}

TEST(Prompt, PlaceholdersAndErrors) {
  const Ontology o = shipped();
  EXPECT_EQ(render_prompt("n={{view_count}}; {{views}}", o, 4), "n=4; 4 composite views");
  EXPECT_EQ(render_prompt("no placeholders { } }}", o, 1), "no placeholders { } }}");
  const nlohmann::ordered_json schema =
      nlohmann::ordered_json::parse(render_prompt("{{json_schema}}", o, 1));
  EXPECT_EQ(schema, answer_schema(o));
  EXPECT_THROW(render_prompt("{{ontolgy}}", o, 1), core::Error);
  EXPECT_THROW(render_prompt("{{ontology", o, 1), core::Error);
  EXPECT_THROW(render_prompt("{{views}}", o, 0), core::Error);
  EXPECT_THROW(load_prompt_template("/nonexistent/prompt.txt"), core::Error);
}

// A template without {{ontology}} would send the model no class definitions: an error naming the
// file, as the stage meets it when it loads the configured prompt.
TEST(Prompt, TemplateWithoutOntologyPlaceholderNamesTheFile) {
  const std::string path = ::testing::TempDir() + "/ctxmap_prompt_no_ontology.txt";
  {
    std::ofstream out(path);
    out << "Classify the object.\n{{output_format}}\n";
  }
  try {
    load_prompt_template(path);
    ADD_FAILURE() << "accepted";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.location().file, path);
    EXPECT_TRUE(contains(e.what(), "{{ontology}}")) << e.what();
  }
  std::remove(path.c_str());
}

// Under JSON-only output the CoT reasoning has to live in the answer: a `reasoning` string, the
// first field, which the cot prompt asks for.
TEST(AnswerSchema, CotPutsReasoningFirst) {
  EXPECT_EQ(answer_form("cot"), AnswerForm::kReasoningFirst);
  EXPECT_EQ(answer_form("direct"), AnswerForm::kAnswerOnly);
  const nlohmann::ordered_json s = answer_schema(shipped(), AnswerForm::kReasoningFirst);
  std::vector<std::string> order;
  for (const auto& [key, value] : s["properties"].items()) order.push_back(key);
  EXPECT_EQ(order, (std::vector<std::string>{"reasoning", "object_class", "movability",
                                             "short_explanation"}));
  EXPECT_EQ(s["required"][0], "reasoning");
  EXPECT_EQ(s["properties"]["reasoning"]["type"], "string");
  EXPECT_EQ(answer_schema(shipped()), answer_schema(shipped(), AnswerForm::kAnswerOnly));
  EXPECT_EQ(output_format(shipped(), AnswerForm::kReasoningFirst).rfind("{\"reasoning\": ", 0), 0u);
  const std::string prompt = render_prompt(load_prompt_template(kSource + "/prompts/cot_json.txt"),
                                           shipped(), 2, AnswerForm::kReasoningFirst);
  EXPECT_TRUE(contains(prompt, "\"reasoning\" field")) << prompt;
  EXPECT_FALSE(contains(prompt, "After your reasoning")) << prompt;
  EXPECT_TRUE(contains(prompt, output_format(shipped(), AnswerForm::kReasoningFirst)));
}

TEST(AnswerSchema, StrictModeShape) {
  const nlohmann::ordered_json s = answer_schema(shipped());
  EXPECT_EQ(s["type"], "object");
  EXPECT_EQ(s["additionalProperties"], false);
  EXPECT_EQ(s["required"],
            nlohmann::ordered_json({"object_class", "movability", "short_explanation"}));
  std::vector<std::string> order;
  for (const auto& [key, value] : s["properties"].items()) order.push_back(key);
  EXPECT_EQ(order, (std::vector<std::string>{"object_class", "movability", "short_explanation"}));
  EXPECT_EQ(s["properties"]["movability"]["enum"],
            nlohmann::ordered_json({"immovable", "movable", "mobile"}));
  for (const auto& [key, value] : s["properties"].items())
    EXPECT_EQ(value["type"], "string") << key;
}

TEST(AnswerSchema, ExtraPropertyIsRequiredWithItsValues) {
  const nlohmann::ordered_json s = answer_schema(with_functional_state());
  EXPECT_EQ(s["required"].size(), 4u);
  EXPECT_EQ(s["required"][3], "functional_state");
  EXPECT_EQ(s["properties"]["functional_state"]["enum"],
            nlohmann::ordered_json({"in_use", "idle", "unknown"}));
}

}  // namespace
}  // namespace ctxmap::reasoning
