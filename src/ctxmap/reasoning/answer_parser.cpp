#include "ctxmap/reasoning/answer_parser.hpp"

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>
#include <unordered_map>
#include <utility>
#include <vector>

namespace ctxmap::reasoning {

namespace {

using nlohmann::json;

// Lowercase, '-' and '_' as spaces, runs of whitespace collapsed, ends trimmed, and stray
// punctuation a model puts around a single word ("Mobile.", "'fixed'") dropped.
std::string normalize_word(std::string_view text) {
  std::string out;
  bool space = false;
  for (char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (std::isspace(c) || ch == '-' || ch == '_') {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += static_cast<char>(std::tolower(c));
  }
  const std::string strip = ".,;:!'\"`*";
  const std::size_t b = out.find_first_not_of(strip);
  if (b == std::string::npos) return "";
  const std::size_t e = out.find_last_not_of(strip);
  out = out.substr(b, e - b + 1);
  while (!out.empty() && out.back() == ' ') out.pop_back();
  while (!out.empty() && out.front() == ' ') out.erase(out.begin());
  return out;
}

struct Candidates {
  std::vector<json> objects;  // parsed top-level objects, in reply order
  std::string parse_error;    // of the last span that looked like an object but did not parse
};

// Ends (inclusive) of the balanced objects whose '{' a string-aware scan from `begin` meets
// outside strings; npos for those the text ends before closing. One scan serves every start it
// meets, because from any such start a fresh scan would see the same strings: this keeps a reply
// of many unclosed braces linear instead of quadratic.
void scan_objects(const std::string& raw, std::size_t begin,
                  std::unordered_map<std::size_t, std::size_t>& ends) {
  std::vector<std::size_t> open;
  bool in_string = false;
  for (std::size_t i = begin; i < raw.size(); ++i) {
    const char c = raw[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{') {
      open.push_back(i);
    } else if (c == '}' && !open.empty()) {
      ends[open.back()] = i;
      open.pop_back();
      if (open.empty()) break;  // the object at `begin` is closed; what follows is prose again
    }
  }
  for (std::size_t o : open) ends[o] = std::string::npos;
}

// Prose outside the objects is never string-scanned, so an apostrophe or a stray quote in the
// reasoning text cannot swallow the JSON that follows it.
Candidates find_objects(const std::string& raw) {
  Candidates out;
  std::unordered_map<std::size_t, std::size_t> ends;
  std::size_t pos = 0;
  while ((pos = raw.find('{', pos)) != std::string::npos) {
    if (!ends.count(pos)) scan_objects(raw, pos, ends);
    const std::size_t end = ends[pos];
    if (end == std::string::npos) {
      if (out.parse_error.empty()) out.parse_error = "a JSON object is not closed";
      ++pos;
      continue;
    }
    json parsed = json::parse(raw.begin() + static_cast<std::ptrdiff_t>(pos),
                              raw.begin() + static_cast<std::ptrdiff_t>(end) + 1, nullptr, false);
    if (parsed.is_discarded() || !parsed.is_object()) {
      // Inner objects may still be whole (a broken wrapper around a good answer).
      out.parse_error = "broken JSON: " + raw.substr(pos, std::min<std::size_t>(end - pos + 1, 80));
      ++pos;
      continue;
    }
    out.objects.push_back(std::move(parsed));
    pos = end + 1;
  }
  return out;
}

bool has_answer_keys(const json& o) {
  return o.contains(kFieldObjectClass) && o.contains(kFieldMovability);
}

std::string trim(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

void append(std::string& reason, const std::string& note) {
  reason += (reason.empty() ? "" : "; ") + note;
}

ParsedAnswer unknown(const Ontology& ontology, std::string reason) {
  ParsedAnswer a;
  for (const Property& p : ontology.properties) a.properties[p.name] = std::string(kUnknownValue);
  a.reason = std::move(reason);
  return a;
}

}  // namespace

std::string_view to_string(AnswerStatus s) {
  return s == AnswerStatus::kOk ? "ok" : "unknown";
}

std::optional<core::Movability> normalize_movability(std::string_view text) {
  static const std::vector<std::pair<const char*, core::Movability>> words = {
      {"immovable", core::Movability::kImmovable},
      {"static", core::Movability::kImmovable},
      {"fixed", core::Movability::kImmovable},
      {"stationary", core::Movability::kImmovable},
      {"infrastructure", core::Movability::kImmovable},
      {"unmovable", core::Movability::kImmovable},
      {"not movable", core::Movability::kImmovable},
      {"non movable", core::Movability::kImmovable},
      {"movable", core::Movability::kMovable},
      {"moveable", core::Movability::kMovable},
      {"transportable", core::Movability::kMovable},
      {"portable", core::Movability::kMovable},
      {"mobile", core::Movability::kMobile},
      {"dynamic", core::Movability::kMobile},
      {"self moving", core::Movability::kMobile},
      {"selfmoving", core::Movability::kMobile},
      {"moving", core::Movability::kMobile},
  };
  const std::string word = normalize_word(text);
  for (const auto& [w, m] : words)
    if (word == w) return m;
  return std::nullopt;
}

ParsedAnswer parse_answer(const std::string& raw, const Ontology& ontology) {
  try {
    const Candidates found = find_objects(raw);
    const json* answer = nullptr;
    for (auto it = found.objects.rbegin(); it != found.objects.rend() && !answer; ++it)
      if (has_answer_keys(*it)) answer = &*it;
    if (!answer) {
      if (!found.objects.empty()) {
        const json& last = found.objects.back();
        const char* missing =
            last.contains(kFieldObjectClass) ? kFieldMovability : kFieldObjectClass;
        return unknown(ontology, std::string("the JSON answer has no '") + missing + "' field");
      }
      if (!found.parse_error.empty()) return unknown(ontology, found.parse_error);
      return unknown(ontology, "no JSON object in the reply");
    }

    const json& cls = (*answer)[kFieldObjectClass];
    const json& mov = (*answer)[kFieldMovability];
    if (!cls.is_string() || trim(cls.get<std::string>()).empty())
      return unknown(ontology, "object_class is empty or not a string");
    if (!mov.is_string()) return unknown(ontology, "movability is not a string: " + mov.dump());
    const std::optional<core::Movability> m = normalize_movability(mov.get<std::string>());
    if (!m) return unknown(ontology, "invalid movability '" + mov.get<std::string>() + "'");

    ParsedAnswer a;
    a.object_class = trim(cls.get<std::string>());
    a.movability = *m;
    a.status = AnswerStatus::kOk;
    if (answer->contains(kFieldExplanation) && (*answer)[kFieldExplanation].is_string())
      a.explanation = trim((*answer)[kFieldExplanation].get<std::string>());
    else
      append(a.reason, std::string("no '") + kFieldExplanation + "' string");

    for (const Property& p : ontology.properties) {
      a.properties[p.name] = std::string(kUnknownValue);
      if (!answer->contains(p.name) || !(*answer)[p.name].is_string()) {
        append(a.reason, "no '" + p.name + "' string");
        continue;
      }
      const std::string given = (*answer)[p.name].get<std::string>();
      const std::string key = normalize_word(given);
      bool matched = false;
      for (const std::string& v : p.values)
        if (normalize_word(v) == key) {
          a.properties[p.name] = v;
          matched = true;
          break;
        }
      if (!matched) append(a.reason, p.name + " '" + given + "' is not an allowed value");
    }
    return a;
  } catch (const std::exception& e) {
    // The parsing above is meant not to throw; this keeps a surprise in a reply from ending a run.
    return unknown(ontology, std::string("could not parse the reply: ") + e.what());
  }
}

}  // namespace ctxmap::reasoning
