#include "ctxmap/reasoning/answer_parser.hpp"

#include <gtest/gtest.h>

namespace ctxmap::reasoning {
namespace {

using core::Movability;

Ontology shipped() {
  return load_ontology(std::string(CTXMAP_SOURCE_DIR) + "/prompts/ontology.yaml");
}

Ontology with_functional_state() {
  Ontology o = shipped();
  o.properties.push_back(
      {"functional_state", "Whether the object is in use.", {"in_use", "idle", "unknown"}});
  return o;
}

void expect_unknown(const ParsedAnswer& a, const std::string& reason_part) {
  EXPECT_EQ(a.status, AnswerStatus::kUnknown);
  EXPECT_EQ(a.object_class, "unknown");
  EXPECT_EQ(a.movability, Movability::kUnknown);
  EXPECT_NE(a.reason.find(reason_part), std::string::npos) << a.reason;
}

// The CoT answer form: the reasoning comes first, inside the answer object.
TEST(AnswerParser, ReasoningFieldFirstIsAccepted) {
  const ParsedAnswer a = parse_answer(
      R"({"reasoning": "View 1: a wooden {pallet} on the floor, no wheels.", )"
      R"("object_class": "pallet", "movability": "movable", "short_explanation": "loose"})",
      shipped());
  EXPECT_EQ(a.status, AnswerStatus::kOk);
  EXPECT_EQ(a.object_class, "pallet");
  EXPECT_EQ(a.movability, Movability::kMovable);
  EXPECT_TRUE(a.reason.empty()) << a.reason;
}

TEST(AnswerParser, ValidJson) {
  const ParsedAnswer a = parse_answer(R"({"object_class": "pallet", "movability": "movable", )"
                                      R"("short_explanation": "On the floor."})",
                                      shipped());
  EXPECT_EQ(a.status, AnswerStatus::kOk);
  EXPECT_EQ(a.object_class, "pallet");
  EXPECT_EQ(a.movability, Movability::kMovable);
  EXPECT_EQ(a.explanation, "On the floor.");
  EXPECT_TRUE(a.reason.empty()) << a.reason;
  EXPECT_TRUE(a.properties.empty());
  EXPECT_EQ(to_string(a.status), "ok");
}

TEST(AnswerParser, JsonAfterReasoningText) {
  const ParsedAnswer a = parse_answer(
      "1. Perception: the object's wheels and the operator's handle {sic} suggest a carrier.\n"
      "2. Multi-view aggregation: all \"three\" views agree.\n"
      "3. Reasoning: it's a pallet jack.\n"
      R"({"object_class": "pallet jack", "movability": "mobile", "short_explanation": "Wheels."})"
      "\nHope this helps!",
      shipped());
  EXPECT_EQ(a.status, AnswerStatus::kOk);
  EXPECT_EQ(a.object_class, "pallet jack");
  EXPECT_EQ(a.movability, Movability::kMobile);
}

TEST(AnswerParser, FencedJson) {
  const ParsedAnswer a = parse_answer(
      "Here is the answer:\n```json\n{\n  \"object_class\": \"rack\",\n  \"movability\": "
      "\"immovable\",\n  \"short_explanation\": \"Bolted to the floor.\"\n}\n```\n",
      shipped());
  EXPECT_EQ(a.status, AnswerStatus::kOk);
  EXPECT_EQ(a.object_class, "rack");
  EXPECT_EQ(a.movability, Movability::kImmovable);
}

TEST(AnswerParser, LastCompleteObjectWithTheKeysWins) {
  const ParsedAnswer a = parse_answer(
      R"(Draft: {"object_class": "box", "movability": "movable", "short_explanation": "x"}
Views: {"view": 1, "note": "left"}
Corrected: {"object_class": "container", "movability": "movable", "short_explanation": "y"}
Schema reminder: {"type": "object")",
      shipped());
  EXPECT_EQ(a.status, AnswerStatus::kOk);
  EXPECT_EQ(a.object_class, "container");
  EXPECT_EQ(a.explanation, "y");
}

TEST(AnswerParser, BrokenJson) {
  expect_unknown(parse_answer(R"({"object_class": "box", "movability": "movable",})", shipped()),
                 "broken JSON");
  expect_unknown(parse_answer(R"({"object_class": "box", "movability": "mov)", shipped()),
                 "not closed");
}

TEST(AnswerParser, NoJson) {
  expect_unknown(parse_answer("I cannot tell what this is.", shipped()), "no JSON object");
  expect_unknown(parse_answer("", shipped()), "no JSON object");
}

TEST(AnswerParser, MissingFields) {
  expect_unknown(parse_answer(R"({"object_class": "box"})", shipped()), "'movability'");
  expect_unknown(parse_answer(R"({"movability": "mobile"})", shipped()), "'object_class'");
  expect_unknown(parse_answer(R"({"object_class": "  ", "movability": "mobile"})", shipped()),
                 "object_class");
  expect_unknown(parse_answer(R"({"object_class": 3, "movability": "mobile"})", shipped()),
                 "object_class");
}

TEST(AnswerParser, InvalidMovability) {
  expect_unknown(parse_answer(R"({"object_class": "box", "movability": "semi-mobile"})", shipped()),
                 "invalid movability 'semi-mobile'");
  expect_unknown(parse_answer(R"({"object_class": "box", "movability": "unknown"})", shipped()),
                 "invalid movability");
  expect_unknown(parse_answer(R"({"object_class": "box", "movability": 2})", shipped()),
                 "not a string");
}

TEST(AnswerParser, MovabilitySynonyms) {
  const std::vector<std::pair<std::string, Movability>> cases = {
      {"Immovable", Movability::kImmovable},
      {"  STATIC ", Movability::kImmovable},
      {"fixed", Movability::kImmovable},
      {"Stationary", Movability::kImmovable},
      {"infrastructure", Movability::kImmovable},
      {"moveable", Movability::kMovable},
      {"Transportable", Movability::kMovable},
      {"portable.", Movability::kMovable},
      {"MOBILE", Movability::kMobile},
      {"dynamic", Movability::kMobile},
      {"self-moving", Movability::kMobile},
      {"Self moving", Movability::kMobile},
      {"self_moving", Movability::kMobile},
      {"moving", Movability::kMobile},
  };
  for (const auto& [text, expected] : cases) {
    const ParsedAnswer a = parse_answer(
        R"({"object_class": "thing", "movability": ")" + text + R"(", "short_explanation": ""})",
        shipped());
    EXPECT_EQ(a.status, AnswerStatus::kOk) << text;
    EXPECT_EQ(a.movability, expected) << text;
  }
  EXPECT_FALSE(normalize_movability("movable object").has_value());
  EXPECT_FALSE(normalize_movability("unknown").has_value());
  EXPECT_FALSE(normalize_movability("").has_value());
}

TEST(AnswerParser, BracesAndQuotesInsideStrings) {
  const ParsedAnswer a = parse_answer(
      R"(Answer: {"object_class": "box {small}", "movability": "movable",
"short_explanation": "Label says \"}{\" and {\"x\": 1}; it sits on the floor."} done)",
      shipped());
  EXPECT_EQ(a.status, AnswerStatus::kOk);
  EXPECT_EQ(a.object_class, "box {small}");
  EXPECT_EQ(a.explanation, R"(Label says "}{" and {"x": 1}; it sits on the floor.)");
}

TEST(AnswerParser, NestedObjectInsideAnswer) {
  const ParsedAnswer a = parse_answer(
      R"({"object_class": "AMR", "movability": "mobile", "short_explanation": "Drives.",
          "evidence": {"views": [1, 2], "labels": {"text": "AMR-3"}}})",
      shipped());
  EXPECT_EQ(a.status, AnswerStatus::kOk);
  EXPECT_EQ(a.object_class, "AMR");
}

TEST(AnswerParser, BrokenWrapperAroundAGoodAnswer) {
  const ParsedAnswer a = parse_answer(
      R"({"answer": {"object_class": "wall", "movability": "fixed"}, oops})", shipped());
  EXPECT_EQ(a.status, AnswerStatus::kOk);
  EXPECT_EQ(a.movability, Movability::kImmovable);
}

TEST(AnswerParser, MissingExplanationIsNoted) {
  const ParsedAnswer a =
      parse_answer(R"({"object_class": "box", "movability": "movable"})", shipped());
  EXPECT_EQ(a.status, AnswerStatus::kOk);
  EXPECT_TRUE(a.explanation.empty());
  EXPECT_NE(a.reason.find("short_explanation"), std::string::npos);
}

TEST(AnswerParser, ExtraOntologyProperty) {
  const Ontology o = with_functional_state();
  const ParsedAnswer a = parse_answer(
      R"({"object_class": "forklift", "movability": "mobile", "short_explanation": "Driver.",
          "functional_state": " In Use "})",
      o);
  EXPECT_EQ(a.status, AnswerStatus::kOk);
  ASSERT_EQ(a.properties.count("functional_state"), 1u);
  EXPECT_EQ(a.properties.at("functional_state"), "in_use");
  EXPECT_TRUE(a.reason.empty()) << a.reason;

  const ParsedAnswer bad = parse_answer(
      R"({"object_class": "forklift", "movability": "mobile", "short_explanation": "x",
          "functional_state": "broken"})",
      o);
  EXPECT_EQ(bad.status, AnswerStatus::kOk);
  EXPECT_EQ(bad.properties.at("functional_state"), "unknown");
  EXPECT_NE(bad.reason.find("functional_state 'broken'"), std::string::npos) << bad.reason;

  const ParsedAnswer missing = parse_answer(
      R"({"object_class": "forklift", "movability": "mobile", "short_explanation": "x"})", o);
  EXPECT_EQ(missing.properties.at("functional_state"), "unknown");

  const ParsedAnswer failed = parse_answer("nothing", o);
  EXPECT_EQ(failed.properties.at("functional_state"), "unknown");
}

TEST(AnswerParser, NeverThrowsOnGarbage) {
  const Ontology o = with_functional_state();
  const std::vector<std::string> replies = {
      "{",
      "}",
      "{{{{",
      "}}}}{",
      "\"",
      "{\"",
      R"({"a": "\)",
      "{\"object_class\": null}",
      std::string("{\"object_class\": \"\xff\xfe\", \"movability\": \"mobile\"}"),
      std::string(100000, '{'),
      "[1, 2, {\"object_class\": \"x\", \"movability\": \"mobile\"}]"};
  for (const std::string& r : replies) {
    EXPECT_NO_THROW({
      const ParsedAnswer a = parse_answer(r, o);
      (void)a;
    }) << r.substr(0, 40);
  }
}

}  // namespace
}  // namespace ctxmap::reasoning
