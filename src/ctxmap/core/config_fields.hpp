#pragma once
// One declaration of a config struct's fields drives reading it from YAML (unknown keys are errors,
// errors name file, line and field), printing its documented defaults, and writing it back.
//
// A struct declares its fields once, found by argument-dependent lookup:
//   template <class V> void visit_fields(V& v, MyConfig& c) {
//     v.field("rate_hz", c.rate_hz, "frame rate [Hz]");
//     v.choice("mode", c.mode, {"fast", "exact"}, "which algorithm");
//     v.section("noise", c.noise, "sensor noise");          // a nested struct with visit_fields
//     v.list("objects", c.objects, "objects in the scene"); // std::vector of such structs
//   }
// Fields are optional unless declared with v.required(...): a missing key keeps the default.
//
// Admissible values are declared with the field, so a bad value is caught where it is read (the
// error names file, line and key) and, by core::validate(), in a struct built in code (the same
// message without the file):
//     v.field("resolution", c.resolution, "cell size [m]", core::above(0.0));
//     v.field("jitter", c.jitter, "fraction of the delay", core::in_range(0.0, 1.0));
//     v.rule("base_url", starts_with_http(c.base_url), "must start with http:// or https://");
// A rule is checked where it stands among the fields, so it goes after every field it reads.

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <concepts>
#include <initializer_list>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "ctxmap/core/error.hpp"
#include "ctxmap/core/geometry.hpp"

namespace ctxmap::core {

template <class V>
void visit_fields(V& v, XyzRpy& p) {
  v.field("x", p.x, "[m]");
  v.field("y", p.y, "[m]");
  v.field("z", p.z, "[m]");
  v.field("roll", p.roll, "[rad]");
  v.field("pitch", p.pitch, "[rad]; positive tilts the x axis down");
  v.field("yaw", p.yaw, "[rad]");
}

// The closed or open interval a numeric field must lie in.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  bool holds(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  // "> 0", ">= 1", "in [0, 1]": what follows "must be".
  std::string describe() const;
};
inline Bounds at_least(double lo) {
  return {lo, std::numeric_limits<double>::infinity()};
}
inline Bounds above(double lo) {
  return {lo, std::numeric_limits<double>::infinity(), true};
}
inline Bounds in_range(double lo, double hi) {
  return {lo, hi};
}

// Why a numeric value breaks its bounds, or empty when it does not.
template <class T>
std::string bounds_violation(const T& value, const Bounds& b) {
  if constexpr (std::is_arithmetic_v<T> && !std::same_as<T, bool>) {
    if (b.holds(static_cast<double>(value))) return {};
    std::ostringstream got;
    got << value;
    return b.describe() + " (got " + got.str() + ")";
  } else {
    static_assert(std::is_arithmetic_v<T>, "bounds apply to numeric fields");
    return {};
  }
}

class YamlReader;
template <class T>
concept Visitable = requires(YamlReader& r, T& t) {
  visit_fields(r, t);
};

// Human-readable scalar/sequence conversion shared by reader and writers.
namespace detail {
template <class T>
struct is_vector : std::false_type {};
template <class T>
struct is_vector<std::vector<T>> : std::true_type {};
template <class T>
struct is_array : std::false_type {};
template <class T, std::size_t N>
struct is_array<std::array<T, N>> : std::true_type {};
}  // namespace detail

class YamlReader {
 public:
  YamlReader(YAML::Node node, std::string file, std::string path)
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}
  ~YamlReader() = default;

  template <class T>
  void field(std::string_view key, T& value, std::string_view /*doc*/) {
    read(key, value, false);
  }
  template <class T>
  void field(std::string_view key, T& value, std::string_view /*doc*/, const Bounds& bounds) {
    read(key, value, false);
    check_bounds(key, value, bounds);
  }
  template <class T>
  void required(std::string_view key, T& value, std::string_view /*doc*/) {
    read(key, value, true);
  }
  void choice(std::string_view key, std::string& value, std::initializer_list<const char*> options,
              std::string_view /*doc*/);
  // A condition on the fields read so far; `key` names the field the error points at.
  void rule(std::string_view key, bool holds, const std::string& message) const;
  template <class T>
  void section(std::string_view key, T& value, std::string_view /*doc*/) {
    read(key, value, false);
  }
  template <class T>
  void list(std::string_view key, std::vector<T>& value, std::string_view /*doc*/) {
    read(key, value, false);
  }

  // Throws naming the first key that no visit_fields declared, or that the mapping repeats.
  void finish() const;

  // Parses one node into any supported type; path names it in errors.
  template <class T>
  static void parse(const YAML::Node& node, T& out, const std::string& file,
                    const std::string& path);

  [[noreturn]] static void fail(const YAML::Node& node, const std::string& file,
                                const std::string& path, const std::string& message);

 private:
  template <class T>
  void check_bounds(std::string_view key, const T& value, const Bounds& bounds) const {
    const std::string why = bounds_violation(value, bounds);
    if (why.empty()) return;
    const std::string k(key);
    const YAML::Node child = node_[k];
    fail(child ? child : node_, file_, path_.empty() ? k : path_ + "." + k, "must be " + why);
  }
  template <class T>
  void read(std::string_view key, T& value, bool is_required) {
    const std::string k(key);
    seen_.insert(k);
    const std::string p = path_.empty() ? k : path_ + "." + k;
    const YAML::Node child = node_[k];
    if (!child || child.IsNull()) {
      if (is_required) fail(node_, file_, p, "required field is missing");
      return;
    }
    parse(child, value, file_, p);
  }

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::set<std::string> seen_;
};

template <class T>
void YamlReader::parse(const YAML::Node& node, T& out, const std::string& file,
                       const std::string& path) {
  if constexpr (Visitable<T>) {
    if (!node.IsMap()) fail(node, file, path, "expected a mapping of fields");
    YamlReader sub(node, file, path);
    visit_fields(sub, out);
    sub.finish();
  } else if constexpr (detail::is_vector<T>::value) {
    if (!node.IsSequence()) fail(node, file, path, "expected a sequence");
    T result;
    result.resize(node.size());
    for (std::size_t i = 0; i < node.size(); ++i)
      parse(node[i], result[i], file, path + "[" + std::to_string(i) + "]");
    out = std::move(result);
  } else if constexpr (detail::is_array<T>::value) {
    if (!node.IsSequence() || node.size() != out.size())
      fail(node, file, path, "expected a sequence of " + std::to_string(out.size()) + " values");
    for (std::size_t i = 0; i < out.size(); ++i)
      parse(node[i], out[i], file, path + "[" + std::to_string(i) + "]");
  } else {
    if (!node.IsScalar()) fail(node, file, path, "expected a single value");
    try {
      out = node.as<T>();
    } catch (const YAML::Exception&) {
      std::string what = "a value";
      if constexpr (std::same_as<T, bool>)
        what = "true or false";
      else if constexpr (std::integral<T>)
        what = "an integer";
      else if constexpr (std::floating_point<T>)
        what = "a number";
      fail(node, file, path, "expected " + what + ", got '" + node.Scalar() + "'");
    }
    if constexpr (std::floating_point<T>) {
      if (!std::isfinite(out)) fail(node, file, path, "must be a finite number");
    }
  }
}

// Reads a whole config struct from a YAML document.
template <class T>
void read_yaml(const YAML::Node& node, T& out, const std::string& file,
               const std::string& path = "") {
  YamlReader::parse(node, out, file, path);
}

// Loads and parses a YAML file; syntax errors come back as core::Error with the line.
YAML::Node load_yaml_file(const std::string& path);

// Prints `key: default  # doc` lines, nested by section: what `ctxmap config defaults` shows.
class DefaultsPrinter {
 public:
  explicit DefaultsPrinter(int indent = 0) : indent_(indent) {}
  template <class T>
  void field(std::string_view key, T& value, std::string_view doc) {
    emit(key, value, doc);
  }
  template <class T>
  void field(std::string_view key, T& value, std::string_view doc, const Bounds& bounds) {
    emit(key, value, std::string(doc) + " (must be " + bounds.describe() + ")");
  }
  template <class T>
  void required(std::string_view key, T& value, std::string_view doc) {
    emit(key, value, std::string(doc) + " (required)");
  }
  void rule(std::string_view, bool, const std::string&) const {}
  void choice(std::string_view key, std::string& value, std::initializer_list<const char*> options,
              std::string_view doc);
  template <class T>
  void section(std::string_view key, T& value, std::string_view doc) {
    emit(key, value, doc);
  }
  // Lists print their default entries, or when empty the fields one entry takes, so the output
  // documents list items too.
  template <class T>
  void list(std::string_view key, std::vector<T>& value, std::string_view doc) {
    if constexpr (Visitable<T>) {
      line(std::string(key) + ":", std::string(doc) + (value.empty() ? " (default: none)" : ""));
      std::vector<T> entries = value.empty() ? std::vector<T>(1) : value;
      for (std::size_t i = 0; i < entries.size(); ++i) {
        line("  -", value.empty() ? "each entry:" : "");
        DefaultsPrinter sub(indent_ + 4);
        visit_fields(sub, entries[i]);
        out_ << sub.str();
      }
    } else {
      emit(key, value, doc);
    }
  }
  std::string str() const { return out_.str(); }

 private:
  template <class T>
  void emit(std::string_view key, T& value, std::string_view doc) {
    if constexpr (Visitable<T>) {
      line(std::string(key) + ":", doc);
      DefaultsPrinter sub(indent_ + 2);
      visit_fields(sub, value);
      out_ << sub.str();
    } else {
      line(std::string(key) + ": " + scalar_text(value), doc);
    }
  }
  void line(const std::string& text, std::string_view doc);

  template <class T>
  static std::string scalar_text(const T& value) {
    YAML::Emitter e;
    e.SetDoublePrecision(10);
    if constexpr (detail::is_array<T>::value) {
      // yaml-cpp's emitter knows std::vector but not std::array.
      e << YAML::Flow << std::vector<typename T::value_type>(value.begin(), value.end());
    } else {
      e << YAML::Flow << value;
    }
    return e.c_str();
  }

  int indent_;
  std::ostringstream out_;
};

template <class T>
std::string describe_defaults(T config) {
  DefaultsPrinter p;
  visit_fields(p, config);
  return p.str();
}

// Writes a struct back to YAML (values only), e.g. to record the effective config of a run.
class YamlWriter {
 public:
  template <class T>
  void field(std::string_view key, T& value, std::string_view) {
    put(key, value);
  }
  template <class T>
  void field(std::string_view key, T& value, std::string_view, const Bounds&) {
    put(key, value);
  }
  template <class T>
  void required(std::string_view key, T& value, std::string_view) {
    put(key, value);
  }
  void choice(std::string_view key, std::string& value, std::initializer_list<const char*>,
              std::string_view) {
    put(key, value);
  }
  void rule(std::string_view, bool, const std::string&) const {}
  template <class T>
  void section(std::string_view key, T& value, std::string_view) {
    put(key, value);
  }
  template <class T>
  void list(std::string_view key, std::vector<T>& value, std::string_view) {
    put(key, value);
  }
  YAML::Node node() const { return node_; }

  template <class T>
  static YAML::Node to_node(T& value) {
    if constexpr (Visitable<T>) {
      YamlWriter w;
      visit_fields(w, value);
      return w.node_;
    } else if constexpr (detail::is_vector<T>::value || detail::is_array<T>::value) {
      YAML::Node seq(YAML::NodeType::Sequence);
      for (auto& v : value) seq.push_back(to_node(v));
      return seq;
    } else {
      return YAML::Node(value);
    }
  }

 private:
  template <class T>
  void put(std::string_view key, T& value) {
    node_[std::string(key)] = to_node(value);
  }
  YAML::Node node_{YAML::NodeType::Map};
};

template <class T>
YAML::Node to_yaml(T config) {
  return YamlWriter::to_node(config);
}

// Checks every bound, choice and rule of a struct built in code: the errors YamlReader gives for a
// file, naming the dotted key (prefixed by `path`) but no file.
class ConfigValidator {
 public:
  explicit ConfigValidator(std::string path) : path_(std::move(path)) {}
  template <class T>
  void field(std::string_view key, T& value, std::string_view doc) {
    if constexpr (Visitable<T>) section(key, value, doc);
  }
  template <class T>
  void field(std::string_view key, T& value, std::string_view, const Bounds& bounds) {
    const std::string why = bounds_violation(value, bounds);
    if (!why.empty()) throw Error("must be " + why, {"", 0, join(key)});
  }
  template <class T>
  void required(std::string_view key, T& value, std::string_view doc) {
    field(key, value, doc);
  }
  void choice(std::string_view key, std::string& value, std::initializer_list<const char*> options,
              std::string_view) const {
    for (const char* o : options)
      if (value == o) return;
    throw Error("'" + value + "' is not one of the allowed values", {"", 0, join(key)});
  }
  template <class T>
  void section(std::string_view key, T& value, std::string_view) {
    ConfigValidator sub(join(key));
    visit_fields(sub, value);
  }
  template <class T>
  void list(std::string_view key, std::vector<T>& value, std::string_view) {
    if constexpr (Visitable<T>)
      for (std::size_t i = 0; i < value.size(); ++i) {
        ConfigValidator sub(join(key) + "[" + std::to_string(i) + "]");
        visit_fields(sub, value[i]);
      }
  }
  void rule(std::string_view key, bool holds, const std::string& message) const {
    if (!holds) throw Error(message, {"", 0, join(key)});
  }

 private:
  std::string join(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  std::string path_;
};

// Throws core::Error naming the first field of `config` (under `path`) that breaks its bounds,
// choices or rules.
template <class T>
void validate(T config, const std::string& path = "") {
  ConfigValidator v(path);
  visit_fields(v, config);
}

}  // namespace ctxmap::core
