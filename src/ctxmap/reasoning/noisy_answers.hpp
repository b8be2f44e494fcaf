#pragma once
// The `noisy` VLM stand-in: the oracle's answer (truth_answers.hpp), changed the ways real model
// answers differ from the truth, at documented, seeded rates, so that fusion's merge-by-name and
// the metrics' class matching meet answers that vary as real ones do. The reply text goes through
// the same parser and normalisation as a model's.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/reasoning/ontology.hpp"
#include "ctxmap/reasoning/truth_answers.hpp"

namespace ctxmap::reasoning {

struct NoisyConfig {
  int seed = 1;
  // Each answer draws, in this order: unknown (unknown_rate); else another class of the scene
  // (class_rate); else the true class, named by a synonym (synonym_rate), with a wrong movability
  // (movability_rate) and spelt another way (spelling_rate), each drawn on its own.
  double unknown_rate = 0.05;
  double class_rate = 0.05;
  double synonym_rate = 0.25;
  double movability_rate = 0.05;
  double spelling_rate = 0.2;
};

template <class V>
void visit_fields(V& v, NoisyConfig& c) {
  v.field("seed", c.seed,
          "seed of the draws; an answer depends on it and on the views the query shows, so a "
          "re-run gives the same answers",
          core::at_least(0));
  v.field("unknown_rate", c.unknown_rate,
          "share of answers that say unknown (class and movability), as a model that cannot tell",
          core::in_range(0.0, 1.0));
  v.field("class_rate", c.class_rate,
          "share of answers naming another class of the scene (with that class's movability)",
          core::in_range(0.0, 1.0));
  v.field("synonym_rate", c.synonym_rate,
          "share of the remaining answers naming the class by a synonym: one of the scene's "
          "aliases for it, or the ontology's 'A or B' examples (rack for shelf)",
          core::in_range(0.0, 1.0));
  v.field("movability_rate", c.movability_rate,
          "share of the remaining answers with one of the two wrong movabilities",
          core::in_range(0.0, 1.0));
  v.field("spelling_rate", c.spelling_rate,
          "share of the remaining answers whose class is spelt in Title Case (Pallet Jack) or as "
          "an identifier (Pallet_jack), which normalisation must undo",
          core::in_range(0.0, 1.0));
}

// Synonyms of `class_name` (normalised comparison, the name itself left out, sorted, unique): the
// aliases of the scene's objects of that class, and the other names of ontology examples that
// join names with " or " ("shelf or rack").
std::vector<std::string> class_synonyms(std::string_view class_name, const io::GroundTruth& truth,
                                        const Ontology& ontology);

// The noisy answer for `truth` (the oracle's), drawn from seed and key (e.g. the query's content
// address) alone.
TruthAnswer noisy_answer(const TruthAnswer& truth, const io::GroundTruth& scene,
                         const Ontology& ontology, const NoisyConfig& config, std::string_view key);

}  // namespace ctxmap::reasoning
