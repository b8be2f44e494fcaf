#include "ctxmap/core/config_fields.hpp"

#include <fstream>

namespace ctxmap::core {

void YamlReader::fail(const YAML::Node& node, const std::string& file, const std::string& path,
                      const std::string& message) {
  const int line = node.Mark().is_null() ? 0 : node.Mark().line + 1;
  throw Error(message, {file, line, path});
}

void YamlReader::choice(std::string_view key, std::string& value,
                        std::initializer_list<const char*> options, std::string_view doc) {
  std::string parsed = value;
  field(key, parsed, doc);
  for (const char* o : options)
    if (parsed == o) {
      value = parsed;
      return;
    }
  std::string allowed;
  for (const char* o : options) allowed += (allowed.empty() ? "" : ", ") + std::string(o);
  const std::string k(key);
  fail(node_[k], file_, path_.empty() ? k : path_ + "." + k,
       "'" + parsed + "' is not one of: " + allowed);
}

std::string Bounds::describe() const {
  auto num = [](double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi)
    return "in " + std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) +
           (hi_open ? ")" : "]");
  if (has_lo) return (lo_open ? "> " : ">= ") + num(lo);
  if (has_hi) return (hi_open ? "< " : "<= ") + num(hi);
  return "any number";
}

void YamlReader::rule(std::string_view key, bool holds, const std::string& message) const {
  if (holds) return;
  const std::string k(key);
  const YAML::Node child = node_[k];
  fail(child ? child : node_, file_, path_.empty() ? k : path_ + "." + k, message);
}

void YamlReader::finish() const {
  std::set<std::string> keys;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    // yaml-cpp keeps the first of two equal keys and drops the second without a word.
    if (!keys.insert(key).second)
      fail(kv.first, file_, path_.empty() ? key : path_ + "." + key, "duplicate key");
    if (!seen_.count(key)) {
      // Name the known keys: a typo is far easier to fix when the right spelling is in the message.
      std::string known;
      for (const auto& s : seen_) known += (known.empty() ? "" : ", ") + s;
      fail(kv.first, file_, path_.empty() ? key : path_ + "." + key,
           "unknown key (known here: " + known + ")");
    }
  }
}

YAML::Node load_yaml_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot open file", {path, 0, ""});
  try {
    return YAML::Load(in);
  } catch (const YAML::ParserException& e) {
    throw Error("YAML syntax error: " + e.msg, {path, e.mark.line + 1, ""});
  }
}

void DefaultsPrinter::choice(std::string_view key, std::string& value,
                             std::initializer_list<const char*> options, std::string_view doc) {
  std::string allowed;
  for (const char* o : options) allowed += (allowed.empty() ? "" : "|") + std::string(o);
  line(std::string(key) + ": " + value, std::string(doc) + " [" + allowed + "]");
}

void DefaultsPrinter::line(const std::string& text, std::string_view doc) {
  out_ << std::string(indent_, ' ') << text;
  if (!doc.empty()) out_ << "  # " << doc;
  out_ << '\n';
}

}  // namespace ctxmap::core
