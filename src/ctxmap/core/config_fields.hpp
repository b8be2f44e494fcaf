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

#include <yaml-cpp/yaml.h>

#include <array>
#include <concepts>
#include <initializer_list>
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
  void required(std::string_view key, T& value, std::string_view /*doc*/) {
    read(key, value, true);
  }
  void choice(std::string_view key, std::string& value, std::initializer_list<const char*> options,
              std::string_view /*doc*/);
  template <class T>
  void section(std::string_view key, T& value, std::string_view /*doc*/) {
    read(key, value, false);
  }
  template <class T>
  void list(std::string_view key, std::vector<T>& value, std::string_view /*doc*/) {
    read(key, value, false);
  }

  // Throws naming the first key that no visit_fields declared.
  void finish() const;

  // Parses one node into any supported type; path names it in errors.
  template <class T>
  static void parse(const YAML::Node& node, T& out, const std::string& file,
                    const std::string& path);

  [[noreturn]] static void fail(const YAML::Node& node, const std::string& file,
                                const std::string& path, const std::string& message);

 private:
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
  void required(std::string_view key, T& value, std::string_view doc) {
    emit(key, value, std::string(doc) + " (required)");
  }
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
  void required(std::string_view key, T& value, std::string_view) {
    put(key, value);
  }
  void choice(std::string_view key, std::string& value, std::initializer_list<const char*>,
              std::string_view) {
    put(key, value);
  }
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

}  // namespace ctxmap::core
