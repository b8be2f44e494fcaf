#include "ctxmap/bag/msg_schema.hpp"

#include <charconv>
#include <cstdlib>
#include <limits>
#include <optional>
#include <set>

#include "ctxmap/core/error.hpp"

namespace ctxmap::bag {
namespace {

struct Line {
  std::string_view text;
  int number = 0;
};

std::vector<Line> split_lines(std::string_view text) {
  std::vector<Line> lines;
  int number = 1;
  while (true) {
    const std::size_t end = text.find('\n');
    std::string_view line = text.substr(0, end);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back({line, number++});
    if (end == std::string_view::npos) break;
    text.remove_prefix(end + 1);
  }
  return lines;
}

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

bool is_separator(std::string_view line) {
  line = trim(line);
  return line.size() >= 3 && line.find_first_not_of('=') == std::string_view::npos;
}

bool is_identifier(std::string_view s) {
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return true;
}

bool is_type_name(std::string_view s) {
  if (s.empty() || s.front() == '/' || s.back() == '/') return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '/') return false;
  return true;
}

std::string_view package_of(std::string_view type) {
  const auto slash = type.find('/');
  return slash == std::string_view::npos ? std::string_view{} : type.substr(0, slash);
}

// Cuts a trailing comment: the first '#' outside quotes.
std::string_view strip_comment(std::string_view s) {
  char quote = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (quote) {
      if (c == '\\')
        ++i;
      else if (c == quote)
        quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#') {
      return trim(s.substr(0, i));
    }
  }
  return trim(s);
}

constexpr int kMaxNesting = 64;

std::optional<FieldKind> primitive(std::string_view base, SchemaDialect dialect) {
  static const std::map<std::string_view, FieldKind> common = {
      {"bool", FieldKind::kBool},       {"int8", FieldKind::kInt8},
      {"uint8", FieldKind::kUint8},     {"int16", FieldKind::kInt16},
      {"uint16", FieldKind::kUint16},   {"int32", FieldKind::kInt32},
      {"uint32", FieldKind::kUint32},   {"int64", FieldKind::kInt64},
      {"uint64", FieldKind::kUint64},   {"float32", FieldKind::kFloat32},
      {"float64", FieldKind::kFloat64}, {"string", FieldKind::kString},
      {"char", FieldKind::kUint8}};
  if (const auto it = common.find(base); it != common.end()) return it->second;
  if (base == "byte") return dialect == SchemaDialect::kRos1 ? FieldKind::kInt8 : FieldKind::kUint8;
  if (dialect == SchemaDialect::kRos2 && base == "wstring") return FieldKind::kWString;
  if (dialect == SchemaDialect::kRos1 && base == "time") return FieldKind::kTime;
  if (dialect == SchemaDialect::kRos1 && base == "duration") return FieldKind::kDuration;
  return std::nullopt;
}

bool is_number_kind(FieldKind k) {
  return k >= FieldKind::kInt8 && k <= FieldKind::kFloat64;
}

// A type token: base (string<=N allowed), then an optional [N], [<=N] or [].
struct TypeSpec {
  FieldKind kind = FieldKind::kMessage;
  std::string type;
  std::uint32_t string_bound = 0;
  ArrayKind array = ArrayKind::kNone;
  std::uint32_t array_size = 0;
};

// The built-in types a definition may omit, with the fields their interfaces define.
std::optional<std::string_view> builtin_text(std::string_view type, SchemaDialect dialect) {
  if (type == "builtin_interfaces/Time" || type == "builtin_interfaces/Duration")
    return "int32 sec\nuint32 nanosec\n";
  if (type == "std_msgs/Header")
    return dialect == SchemaDialect::kRos1 ? "uint32 seq\ntime stamp\nstring frame_id\n"
                                           : "builtin_interfaces/Time stamp\nstring frame_id\n";
  return std::nullopt;
}

class Parser {
 public:
  Parser(std::string_view source, SchemaDialect dialect) : source_(source), dialect_(dialect) {}

  // Splits the text into the root and its MSG: blocks and parses each.
  std::vector<MsgDefinition> parse(std::string_view text, const std::string& root_name) const {
    std::vector<MsgDefinition> defs(1);
    defs[0].name = root_name;
    defs[0].line = 1;
    bool expect_msg = false;
    int separator_line = 0;
    for (const Line& line : split_lines(text)) {
      const std::string_view t = trim(line.text);
      if (is_separator(t)) {
        if (expect_msg) fail(line.number, "two separators without a 'MSG: pkg/Name' line between");
        expect_msg = true;
        separator_line = line.number;
        continue;
      }
      if (t.empty() || t.front() == '#') continue;
      if (expect_msg) {
        defs.push_back(block_header(t, line.number));
        expect_msg = false;
        continue;
      }
      if (t.starts_with("MSG:")) fail(line.number, "'MSG:' line without the '=====' separator");
      parse_line(t, line.number, defs.back());
    }
    if (expect_msg) fail(separator_line, "separator at the end, without a 'MSG:' block");
    return defs;
  }

  [[noreturn]] void fail(int line, const std::string& message) const {
    throw core::Error(message, core::ErrorLocation{std::string(source_), line, ""});
  }

 private:
  MsgDefinition block_header(std::string_view t, int line) const {
    if (!t.starts_with("MSG:"))
      fail(line, "expected 'MSG: pkg/Name' after the separator, found '" + std::string(t) + "'");
    const std::string_view name = trim(t.substr(4));
    if (!is_type_name(name) || package_of(name).empty())
      fail(line, "bad type name '" + std::string(name) + "' after MSG:");
    MsgDefinition def;
    def.name = normalize_type_name(name);
    def.line = line;
    return def;
  }

  void parse_line(std::string_view t, int line, MsgDefinition& def) const {
    const std::size_t space = t.find_first_of(" \t");
    if (space == std::string_view::npos)
      fail(line, "expected '<type> <name>', found '" + std::string(t) + "'");
    const TypeSpec type = parse_type(t.substr(0, space), line);
    std::string_view rest = trim(t.substr(space));
    // "NAME=VALUE" (spaces around '=' allowed) is a constant; a default value may hold '=' only
    // after the field name and a space.
    const auto is_constant = [](std::string_view r) {
      const std::size_t eq = r.find('=');
      return eq != std::string_view::npos && is_identifier(trim(r.substr(0, eq)));
    };
    if (type.kind == FieldKind::kString && is_constant(rest)) {
      add_constant(type, rest, line, def);  // its value may hold '#'
      return;
    }
    rest = strip_comment(rest);
    if (is_constant(rest)) {
      add_constant(type, rest, line, def);
      return;
    }
    add_field(type, rest, line, def);
  }

  void add_field(const TypeSpec& type, std::string_view rest, int line, MsgDefinition& def) const {
    const std::size_t end = rest.find_first_of(" \t");
    const std::string_view name = rest.substr(0, end);
    if (!is_identifier(name)) fail(line, "bad field name '" + std::string(name) + "'");
    for (const auto& f : def.fields)
      if (f.name == name) fail(line, "field '" + std::string(name) + "' defined twice");
    MsgField f;
    f.name = std::string(name);
    f.kind = type.kind;
    f.type = type.type;
    f.string_bound = type.string_bound;
    f.array = type.array;
    f.array_size = type.array_size;
    f.line = line;
    if (end != std::string_view::npos) {
      const std::string_view value = trim(rest.substr(end));
      if (dialect_ == SchemaDialect::kRos1)
        fail(line, "unexpected '" + std::string(value) + "' after field " + f.name +
                       " (ROS 1 fields have no default values)");
      if (type.kind == FieldKind::kMessage)
        fail(line, "field " + f.name + " of message type " + type.type + " cannot have a default");
      check_value(type, value, line);
      f.default_value = std::string(value);
    }
    def.fields.push_back(std::move(f));
  }

  void add_constant(const TypeSpec& type, std::string_view rest, int line,
                    MsgDefinition& def) const {
    const std::size_t eq = rest.find('=');
    const std::string_view name = trim(rest.substr(0, eq));
    std::string_view value = trim(rest.substr(eq + 1));
    if (!is_identifier(name)) fail(line, "bad constant name '" + std::string(name) + "'");
    if (type.kind == FieldKind::kMessage || type.array != ArrayKind::kNone ||
        type.kind == FieldKind::kTime || type.kind == FieldKind::kDuration)
      fail(line, "constant " + std::string(name) + " must have a primitive, non-array type");
    if (value.empty()) fail(line, "constant " + std::string(name) + " has no value");
    if (type.kind == FieldKind::kString) {
      value = string_constant_value(value);
    } else {
      check_value(type, value, line);
    }
    def.constants.push_back({std::string(name), type.kind, type.type, std::string(value), line});
  }

  // A quoted value loses its quotes (and what follows them); an unquoted one keeps everything in
  // ROS 1 and loses a trailing comment in ROS 2.
  std::string_view string_constant_value(std::string_view value) const {
    if (value.front() == '"' || value.front() == '\'') {
      const std::size_t close = value.find(value.front(), 1);
      if (close != std::string_view::npos) return value.substr(1, close - 1);
    }
    return dialect_ == SchemaDialect::kRos1 ? value : strip_comment(value);
  }

  // Light checks of a default or constant value: numbers parse, arrays are bracketed.
  void check_value(const TypeSpec& type, std::string_view value, int line) const {
    if (type.array != ArrayKind::kNone) {
      if (value.size() < 2 || value.front() != '[' || value.back() != ']')
        fail(line, "array value '" + std::string(value) + "' must be written [a, b, ...]");
      return;
    }
    if (type.kind == FieldKind::kBool) {
      static const std::set<std::string_view> ok = {"true", "false", "True", "False", "1", "0"};
      if (!ok.contains(value)) fail(line, "bad bool value '" + std::string(value) + "'");
    } else if (is_number_kind(type.kind)) {
      const std::string s(value);
      char* end = nullptr;
      std::strtod(s.c_str(), &end);
      if (s.empty() || end != s.c_str() + s.size())
        fail(line, "bad " + type.type + " value '" + s + "'");
    }
  }

  std::uint32_t parse_count(std::string_view digits, int line, std::string_view token) const {
    std::uint64_t n = 0;
    const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
    if (digits.empty() || ec != std::errc() || ptr != digits.data() + digits.size() ||
        n > std::numeric_limits<std::uint32_t>::max())
      fail(line, "bad size in type '" + std::string(token) + "'");
    return static_cast<std::uint32_t>(n);
  }

  TypeSpec parse_type(std::string_view token, int line) const {
    TypeSpec spec;
    std::string_view base = token;
    if (token.back() == ']') {
      const std::size_t open = token.rfind('[');
      if (open == std::string_view::npos) fail(line, "bad type '" + std::string(token) + "'");
      const std::string_view inside = token.substr(open + 1, token.size() - open - 2);
      base = token.substr(0, open);
      if (inside.empty()) {
        spec.array = ArrayKind::kSequence;
      } else if (inside.starts_with("<=")) {
        spec.array = ArrayKind::kBounded;
        spec.array_size = parse_count(inside.substr(2), line, token);
      } else {
        spec.array = ArrayKind::kFixed;
        spec.array_size = parse_count(inside, line, token);
      }
    }
    if (const std::size_t le = base.find("<="); le != std::string_view::npos) {
      const std::string_view str = base.substr(0, le);
      if (str != "string" && str != "wstring")
        fail(line, "only strings take a bound (<=N), not '" + std::string(token) + "'");
      spec.string_bound = parse_count(base.substr(le + 2), line, token);
      base = str;
    }
    if (!is_type_name(base)) fail(line, "bad type '" + std::string(token) + "'");
    spec.type = std::string(base);
    if (const auto kind = primitive(base, dialect_)) spec.kind = *kind;
    return spec;
  }

  std::string_view source_;
  SchemaDialect dialect_;
};

// Resolves short type names ("Point", ROS 1's "Header") to the "pkg/Name" of a block, adds the
// built-ins the text omits, and rejects unknown and self-containing types.
class Resolver {
 public:
  Resolver(const Parser& parser, SchemaDialect dialect) : parser_(parser), dialect_(dialect) {}

  std::map<std::string, MsgDefinition> resolve(std::vector<MsgDefinition> defs) {
    for (auto& d : defs) types_.emplace(d.name, std::move(d));  // a repeated block: first wins
    std::vector<std::string> pending;
    for (const auto& [name, def] : types_) pending.push_back(name);
    while (!pending.empty()) {
      const std::string name = pending.back();
      pending.pop_back();
      const std::string pkg(package_of(name));
      for (auto& f : types_.at(name).fields) {
        if (f.kind != FieldKind::kMessage) continue;
        f.type = resolve_name(f.type, pkg, f.line);
        if (!types_.contains(f.type)) pending.push_back(add_builtin(f.type, f.line));
      }
    }
    std::map<std::string, int> state;  // 1: on the path, 2: done
    for (const auto& [name, def] : types_)
      if (state[name] == 0) visit(name, state);
    return std::move(types_);
  }

 private:
  std::string resolve_name(const std::string& raw, const std::string& pkg, int line) const {
    if (raw.find('/') != std::string::npos) return normalize_type_name(raw);
    if (!pkg.empty() && types_.contains(pkg + "/" + raw)) return pkg + "/" + raw;
    std::string found;
    for (const auto& [name, def] : types_) {
      const auto slash = name.rfind('/');
      if (slash == std::string::npos || name.substr(slash + 1) != raw) continue;
      if (!found.empty())
        parser_.fail(line, "type '" + raw + "' is ambiguous: " + found + " or " + name);
      found = name;
    }
    if (!found.empty()) return found;
    if (raw == "Header") return "std_msgs/Header";
    if (!pkg.empty()) return pkg + "/" + raw;
    parser_.fail(line, "unknown type '" + raw + "' (no MSG: block defines it)");
  }

  std::string add_builtin(const std::string& type, int line) {
    const auto text = builtin_text(type, dialect_);
    if (!text) parser_.fail(line, "unknown type '" + type + "' (no MSG: block defines it)");
    const Parser builtin("built-in definition", dialect_);
    auto defs = builtin.parse(*text, type);
    types_.emplace(type, std::move(defs.front()));
    return type;
  }

  // The nesting depth below name (memoized in state: -1 while on the path, else depth + 1). Deep
  // nesting is refused so that decoding cannot exhaust the stack.
  int visit(const std::string& name, std::map<std::string, int>& state) {
    state[name] = -1;
    int depth = 0;
    for (const auto& f : types_.at(name).fields) {
      if (f.kind != FieldKind::kMessage) continue;
      const int s = state[f.type];
      if (s == -1) parser_.fail(f.line, "type " + f.type + " contains itself");
      const int below = s == 0 ? visit(f.type, state) : s - 1;
      if (below + 1 > kMaxNesting)
        parser_.fail(f.line, "types nest deeper than " + std::to_string(kMaxNesting) + " levels");
      depth = std::max(depth, below + 1);
    }
    state[name] = depth + 1;
    return depth;
  }

  const Parser& parser_;
  SchemaDialect dialect_;
  std::map<std::string, MsgDefinition> types_;
};

std::string spelling(const MsgField& f) {
  std::string s = f.type;
  if (f.array == ArrayKind::kFixed) s += "[" + std::to_string(f.array_size) + "]";
  if (f.array == ArrayKind::kBounded || f.array == ArrayKind::kSequence) s += "[]";
  return s;
}

bool same_shape(const MsgField& a, const MsgField& b) {
  const bool seq_a = a.array == ArrayKind::kBounded || a.array == ArrayKind::kSequence;
  const bool seq_b = b.array == ArrayKind::kBounded || b.array == ArrayKind::kSequence;
  if (seq_a != seq_b) return false;
  if (a.array == ArrayKind::kFixed || b.array == ArrayKind::kFixed)
    return a.array == b.array && a.array_size == b.array_size;
  return true;
}

std::string difference(const MsgSchema& a, const MsgDefinition& da, const MsgSchema& b,
                       const MsgDefinition& db, const std::string& prefix) {
  const std::size_t n = std::min(da.fields.size(), db.fields.size());
  for (std::size_t i = 0; i < n; ++i) {
    const MsgField& fa = da.fields[i];
    const MsgField& fb = db.fields[i];
    const std::string path = prefix + fb.name;
    if (fa.name != fb.name)
      return "field " + std::to_string(i + 1) + (prefix.empty() ? "" : " of " + prefix) + " is " +
             fa.name + " in the bag, " + fb.name + " expected";
    const bool kinds_match =
        fa.kind == fb.kind && (fa.kind != FieldKind::kMessage || fa.type == fb.type);
    if (!kinds_match || !same_shape(fa, fb))
      return "field " + path + ": " + spelling(fa) + " in the bag, " + spelling(fb) + " expected";
    if (fa.kind == FieldKind::kMessage) {
      const std::string inner =
          difference(a, a.types.at(fa.type), b, b.types.at(fb.type), path + ".");
      if (!inner.empty()) return inner;
    }
  }
  const std::string where = prefix.empty() ? "" : " in " + prefix.substr(0, prefix.size() - 1);
  if (da.fields.size() > n)
    return "extra field " + prefix + da.fields[n].name + " in the bag" + where;
  if (db.fields.size() > n) return "field " + prefix + db.fields[n].name + " missing in the bag";
  return "";
}

}  // namespace

MsgSchema parse_msg_schema(std::string_view text, std::string_view type_name, SchemaDialect dialect,
                           std::string_view source) {
  Parser parser(source, dialect);
  MsgSchema schema;
  schema.dialect = dialect;
  schema.root = normalize_type_name(type_name);
  Resolver resolver(parser, dialect);
  schema.types = resolver.resolve(parser.parse(text, schema.root));
  return schema;
}

std::string normalize_type_name(std::string_view type) {
  std::string out(type);
  if (const auto at = out.find("/msg/"); at != std::string::npos) out.erase(at, 4);
  return out;
}

std::string schema_difference(const MsgSchema& actual, const MsgSchema& expected) {
  return difference(actual, actual.root_definition(), expected, expected.root_definition(), "");
}

std::string schema_difference(std::string_view bag_schema, std::string_view expected_definition,
                              std::string_view type_name, std::string_view source,
                              SchemaDialect dialect) {
  const MsgSchema actual = parse_msg_schema(bag_schema, type_name, dialect, source);
  const MsgSchema expected =
      parse_msg_schema(expected_definition, type_name, SchemaDialect::kRos2, "expected definition");
  return schema_difference(actual, expected);
}

bool schema_compatible(std::string_view bag_schema, std::string_view expected_definition) {
  return schema_difference(bag_schema, expected_definition, "", "schema").empty();
}

SchemaDialect schema_dialect(std::string_view schema_encoding) {
  if (schema_encoding == "ros2msg") return SchemaDialect::kRos2;
  if (schema_encoding == "ros1msg") return SchemaDialect::kRos1;
  throw core::Error("schema encoding '" + std::string(schema_encoding) +
                    "' is not a ROS message definition (ros2msg or ros1msg)");
}

}  // namespace ctxmap::bag
