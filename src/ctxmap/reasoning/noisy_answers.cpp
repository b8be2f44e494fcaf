#include "ctxmap/reasoning/noisy_answers.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>

#include "ctxmap/core/rng.hpp"
#include "ctxmap/reasoning/sha256.hpp"

namespace ctxmap::reasoning {

namespace {

// The names an ontology example joins with " or ".
std::vector<std::string> or_names(const std::string& example) {
  std::vector<std::string> names;
  std::size_t from = 0;
  for (;;) {
    const std::size_t at = example.find(" or ", from);
    names.push_back(example.substr(from, at == std::string::npos ? std::string::npos : at - from));
    if (at == std::string::npos) break;
    from = at + 4;
  }
  return names;
}

// The scene's classes (normalised) with the movability of their first object in id order.
std::map<std::string, core::Movability> scene_classes(const io::GroundTruth& scene) {
  std::vector<const io::GtObject*> objects;
  for (const auto& o : scene.objects) objects.push_back(&o);
  std::sort(objects.begin(), objects.end(), [](auto* a, auto* b) { return a->id < b->id; });
  std::map<std::string, core::Movability> out;
  for (const auto* o : objects)
    out.try_emplace(core::normalize_class(o->class_name), o->movability);
  return out;
}

std::string title_case(std::string name) {
  bool start = true;
  for (char& ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if (start) ch = static_cast<char>(std::toupper(c));
    start = std::isspace(c) != 0;
  }
  return name;
}

// "pallet jack" -> "Pallet_jack": the other common way a model writes a class identifier.
std::string with_underscores(std::string name) {
  std::replace(name.begin(), name.end(), ' ', '_');
  if (!name.empty()) name[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(name[0])));
  return name;
}

template <class T>
const T& pick(const std::vector<T>& items, core::Rng& rng) {
  return items[std::min(items.size() - 1, static_cast<std::size_t>(rng.uniform() * items.size()))];
}

}  // namespace

std::vector<std::string> class_synonyms(std::string_view class_name, const io::GroundTruth& truth,
                                        const Ontology& ontology) {
  const std::string name = core::normalize_class(class_name);
  std::set<std::string> out;
  for (const auto& o : truth.objects)
    if (core::normalize_class(o.class_name) == name)
      for (const auto& alias : o.aliases) out.insert(core::normalize_class(alias));
  for (const core::Movability m : kOntologyClasses)
    for (const auto& example : ontology.definition(m).examples) {
      std::vector<std::string> names;
      for (const auto& n : or_names(example)) names.push_back(core::normalize_class(n));
      if (names.size() > 1 && std::find(names.begin(), names.end(), name) != names.end())
        out.insert(names.begin(), names.end());
    }
  out.erase(name);
  out.erase("");
  return {out.begin(), out.end()};
}

TruthAnswer noisy_answer(const TruthAnswer& truth, const io::GroundTruth& scene,
                         const Ontology& ontology, const NoisyConfig& config,
                         std::string_view key) {
  // The key's digest seeds the draws, so an answer depends on what the query shows, not on the
  // order in which the stage's workers ask.
  const std::string digest = sha256_hex(key);
  core::Rng rng(static_cast<std::uint64_t>(config.seed),
                std::stoull(digest.substr(0, 16), nullptr, 16));
  if (rng.bernoulli(config.unknown_rate))
    return {std::string(core::kUnknownClass), core::Movability::kUnknown};
  TruthAnswer out = truth;
  if (rng.bernoulli(config.class_rate)) {
    const std::string true_name = core::normalize_class(truth.object_class);
    std::vector<std::pair<std::string, core::Movability>> others;
    for (const auto& [name, movability] : scene_classes(scene))
      if (name != true_name) others.emplace_back(name, movability);
    if (!others.empty()) {
      const auto& [name, movability] = pick(others, rng);
      return {name, movability};
    }
  }
  if (rng.bernoulli(config.synonym_rate)) {
    const auto synonyms = class_synonyms(truth.object_class, scene, ontology);
    if (!synonyms.empty()) out.object_class = pick(synonyms, rng);
  }
  if (rng.bernoulli(config.movability_rate) && out.movability != core::Movability::kUnknown) {
    std::vector<core::Movability> wrong;
    for (const core::Movability m : kOntologyClasses)
      if (m != out.movability) wrong.push_back(m);
    out.movability = pick(wrong, rng);
  }
  if (rng.bernoulli(config.spelling_rate))
    out.object_class =
        rng.bernoulli(0.5) ? title_case(out.object_class) : with_underscores(out.object_class);
  return out;
}

}  // namespace ctxmap::reasoning
