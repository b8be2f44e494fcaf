// The noisy stand-in: its failure rates hold, its draws are reproducible, and every answer it
// gives is one a real model could give for the truth (a synonym, another class of the scene,
// another spelling), which the parser and normalisation turn back into the names compared.
#include "ctxmap/reasoning/noisy_answers.hpp"

#include <gtest/gtest.h>

#include <set>

#include "ctxmap/reasoning/answer_parser.hpp"

namespace ctxmap::reasoning {
namespace {

io::GtObject object(int id, const std::string& cls, core::Movability m,
                    std::vector<std::string> aliases) {
  io::GtObject o;
  o.id = id;
  o.class_name = cls;
  o.movability = m;
  o.aliases = std::move(aliases);
  return o;
}

io::GroundTruth scene() {
  io::GroundTruth gt;
  gt.objects = {object(1, "shelf", core::Movability::kImmovable, {"pallet rack"}),
                object(2, "box", core::Movability::kMovable, {"carton", "cardboard box"}),
                object(3, "box", core::Movability::kMovable, {"package"}),
                object(4, "pallet jack", core::Movability::kMobile, {})};
  return gt;
}

const Ontology& ontology() {
  static const Ontology o =
      load_ontology(std::string(CTXMAP_SOURCE_DIR) + "/prompts/ontology.yaml");
  return o;
}

TEST(ClassSynonyms, SceneAliasesOfTheClassAndTheOntologysOrExamples) {
  EXPECT_EQ(class_synonyms("Box", scene(), ontology()),
            (std::vector<std::string>{"cardboard box", "carton", "package"}));
  // "shelf or rack" in the ontology's examples, "pallet rack" from the scene.
  EXPECT_EQ(class_synonyms("shelf", scene(), ontology()),
            (std::vector<std::string>{"pallet rack", "rack"}));
  EXPECT_TRUE(class_synonyms("pallet_jack", scene(), ontology()).empty());
}

TEST(NoisyAnswer, ZeroRatesGiveTheTruth) {
  NoisyConfig c;
  c.unknown_rate = c.class_rate = c.synonym_rate = c.movability_rate = c.spelling_rate = 0.0;
  const TruthAnswer truth{"box", core::Movability::kMovable};
  for (int k = 0; k < 200; ++k) {
    const TruthAnswer a = noisy_answer(truth, scene(), ontology(), c, std::to_string(k));
    EXPECT_EQ(a.object_class, "box");
    EXPECT_EQ(a.movability, core::Movability::kMovable);
  }
}

TEST(NoisyAnswer, RatesHoldAndEveryAnswerIsOneAModelCouldGive) {
  const NoisyConfig c;  // the documented defaults
  const TruthAnswer truth{"box", core::Movability::kMovable};
  const auto synonyms = class_synonyms("box", scene(), ontology());
  const std::set<std::string> others{"shelf", "pallet jack"};
  constexpr int kDraws = 20000;
  int unknown = 0, other_class = 0, synonym = 0, wrong_movability = 0, respelt = 0;
  for (int k = 0; k < kDraws; ++k) {
    const TruthAnswer a = noisy_answer(truth, scene(), ontology(), c, "query " + std::to_string(k));
    // Through the parser, as a model's reply.
    const ParsedAnswer p = parse_answer(reply_text(a, "noisy"), ontology());
    if (a.object_class == core::kUnknownClass) {
      EXPECT_EQ(p.status, AnswerStatus::kUnknown);
      ++unknown;
      continue;
    }
    ASSERT_EQ(p.status, AnswerStatus::kOk) << a.object_class;
    const std::string name = core::normalize_class(p.object_class);
    respelt += p.object_class != name;
    if (others.count(name)) {
      ++other_class;
      continue;
    }
    if (name != "box") {
      EXPECT_NE(std::find(synonyms.begin(), synonyms.end(), name), synonyms.end()) << name;
      ++synonym;
    }
    wrong_movability += p.movability != core::Movability::kMovable;
  }
  const double n = kDraws;
  EXPECT_NEAR(unknown / n, c.unknown_rate, 0.01);
  const double answered = n * (1 - c.unknown_rate);
  EXPECT_NEAR(other_class / answered, c.class_rate, 0.01);
  const double true_class = answered * (1 - c.class_rate);
  EXPECT_NEAR(synonym / true_class, c.synonym_rate, 0.015);
  EXPECT_NEAR(wrong_movability / true_class, c.movability_rate, 0.01);
  EXPECT_NEAR(respelt / true_class, c.spelling_rate, 0.015);
}

TEST(NoisyAnswer, TheSameQueryGetsTheSameAnswerAndTheSeedChangesThem) {
  NoisyConfig c;
  c.synonym_rate = 0.5;
  const TruthAnswer truth{"box", core::Movability::kMovable};
  int differ = 0;
  for (int k = 0; k < 100; ++k) {
    const std::string key = "views " + std::to_string(k);
    const TruthAnswer a = noisy_answer(truth, scene(), ontology(), c, key);
    const TruthAnswer again = noisy_answer(truth, scene(), ontology(), c, key);
    EXPECT_EQ(a.object_class, again.object_class);
    EXPECT_EQ(a.movability, again.movability);
    NoisyConfig other = c;
    other.seed = 2;
    differ += noisy_answer(truth, scene(), ontology(), other, key).object_class != a.object_class;
  }
  EXPECT_GT(differ, 10);
}

TEST(NoisyAnswer, AnotherClassComesWithItsMovability) {
  NoisyConfig c;
  c.unknown_rate = 0.0;
  c.class_rate = 1.0;
  for (int k = 0; k < 50; ++k) {
    const TruthAnswer a = noisy_answer({"pallet jack", core::Movability::kMobile}, scene(),
                                       ontology(), c, std::to_string(k));
    if (a.object_class == "shelf")
      EXPECT_EQ(a.movability, core::Movability::kImmovable);
    else {
      EXPECT_EQ(a.object_class, "box");
      EXPECT_EQ(a.movability, core::Movability::kMovable);
    }
  }
}

}  // namespace
}  // namespace ctxmap::reasoning
