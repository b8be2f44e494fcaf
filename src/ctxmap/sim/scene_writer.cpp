#include "ctxmap/sim/scene_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <sstream>
#include <utility>
#include <vector>

namespace ctxmap::sim {
namespace {

std::string quoted(const std::string& s) {
  bool plain = !s.empty() && s.front() != ' ' && s.back() != ' ';
  for (const char c : s)
    plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ' ' ||
                      c == '.' || c == '-' || c == '+' || c == '/');
  // Words YAML would read as something other than a string.
  for (const char* w : {"true", "false", "yes", "no", "on", "off", "null", "~", "y", "n"})
    plain = plain && s != w;
  if (plain && (std::isdigit(static_cast<unsigned char>(s.front())) || s.front() == '-' ||
                s.front() == '+' || s.front() == '.'))
    plain = false;
  if (plain) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

// Renders a value as flow YAML. A struct inside another is written whole, so the reader gets
// every field whatever its starting value; a list item only with the fields that differ from a
// default-constructed one, which is where the reader starts each item.
struct Flow {
  static std::string of(double v) { return fmt::format("{}", v); }
  static std::string of(int v) { return fmt::format("{}", v); }
  static std::string of(std::uint64_t v) { return fmt::format("{}", v); }
  static std::string of(bool v) { return v ? "true" : "false"; }
  static std::string of(const std::string& v) { return quoted(v); }
  template <class T, std::size_t N>
  static std::string of(const std::array<T, N>& v) {
    std::string out = "[";
    for (std::size_t i = 0; i < N; ++i) out += (i ? ", " : "") + of(v[i]);
    return out + "]";
  }
  template <class T>
  static std::string of(const std::vector<T>& v) {
    std::string out = "[";
    for (std::size_t i = 0; i < v.size(); ++i) {
      if constexpr (core::Visitable<T>)
        out += (i ? ", " : "") + item(v[i]);
      else
        out += (i ? ", " : "") + of(v[i]);
    }
    return out + "]";
  }
  template <class T>
  requires core::Visitable<T>
  static std::string of(const T& v);
  template <class T>
  static std::string item(const T& v);
};

// Collects (key, rendered value) of a struct's fields.
class FieldCollector {
 public:
  template <class T>
  void field(std::string_view key, T& value, std::string_view) {
    add(key, Flow::of(value));
  }
  template <class T>
  void field(std::string_view key, T& value, std::string_view, const core::Bounds&) {
    add(key, Flow::of(value));
  }
  template <class T>
  void required(std::string_view key, T& value, std::string_view) {
    add(key, Flow::of(value));
    required_.push_back(std::string(key));
  }
  void choice(std::string_view key, std::string& value, std::initializer_list<const char*>,
              std::string_view) {
    add(key, Flow::of(value));
  }
  template <class T>
  void section(std::string_view key, T& value, std::string_view) {
    add(key, Flow::of(value));
  }
  template <class T>
  void list(std::string_view key, std::vector<T>& value, std::string_view) {
    add(key, Flow::of(value));
  }
  void rule(std::string_view, bool, const std::string&) const {}

  std::vector<std::pair<std::string, std::string>> fields_;
  std::vector<std::string> required_;

 private:
  void add(std::string_view key, std::string text) {
    fields_.emplace_back(std::string(key), std::move(text));
  }
};

template <class T>
std::vector<std::pair<std::string, std::string>> all_fields(const T& value) {
  T copy = value;
  FieldCollector c;
  visit_fields(c, copy);
  return c.fields_;
}

// The fields of `value` that differ from a default-constructed T (required ones always).
template <class T>
std::vector<std::pair<std::string, std::string>> changed_fields(const T& value) {
  T copy = value, defaults{};
  FieldCollector now, then;
  visit_fields(now, copy);
  visit_fields(then, defaults);
  std::vector<std::pair<std::string, std::string>> out;
  for (std::size_t i = 0; i < now.fields_.size(); ++i) {
    const bool required = std::find(now.required_.begin(), now.required_.end(),
                                    now.fields_[i].first) != now.required_.end();
    if (required || now.fields_[i].second != then.fields_[i].second) out.push_back(now.fields_[i]);
  }
  return out;
}

std::string map_text(const std::vector<std::pair<std::string, std::string>>& fields) {
  std::string out = "{";
  for (std::size_t i = 0; i < fields.size(); ++i)
    out += (i ? ", " : "") + fields[i].first + ": " + fields[i].second;
  return out + "}";
}

template <class T>
requires core::Visitable<T> std::string Flow::of(const T& v) {
  return map_text(all_fields(v));
}

template <class T>
std::string Flow::item(const T& v) {
  return map_text(changed_fields(v));
}

std::string waypoint(const WaypointSpec& w) {
  std::string out = fmt::format("{{x: {}, y: {}", w.x, w.y);
  if (w.has_yaw) out += fmt::format(", yaw: {}", w.yaw);
  if (w.pause_s != 0) out += fmt::format(", pause_s: {}", w.pause_s);
  return out + "}";
}

template <class T>
void block_fields(std::ostringstream& out, const T& value, const std::string& indent) {
  for (const auto& [k, text] : changed_fields(value)) out << indent << k << ": " << text << '\n';
}

template <class T>
void flow_list(std::ostringstream& out, const std::string& key, const std::vector<T>& items,
               const std::string& indent) {
  if (items.empty()) return;
  out << indent << key << ":\n";
  for (const T& i : items) out << indent << "  - " << Flow::item(i) << '\n';
}

void write_hall(std::ostringstream& out, const HallSpec& hall) {
  HallSpec scalars = hall;
  scalars.walls.clear();
  scalars.markings.clear();
  out << "hall:\n";
  block_fields(out, scalars, "  ");
  flow_list(out, "walls", hall.walls, "  ");
  flow_list(out, "markings", hall.markings, "  ");
}

void write_robot(std::ostringstream& out, const RobotSpec& robot) {
  if (changed_fields(robot).empty()) return;  // the default robot
  RobotSpec rest = robot;
  rest.lasers = default_lasers();
  out << "robot:\n";
  block_fields(out, rest, "  ");
  if (Flow::of(robot.lasers) != Flow::of(default_lasers()))
    flow_list(out, "lasers", robot.lasers, "  ");
}

}  // namespace

std::string write_scene_yaml(const Scene& scene, const std::string& header) {
  std::ostringstream out;
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);) out << "# " << line << '\n';
  out << "name: " << quoted(scene.name) << '\n';
  out << "seed: " << scene.seed << "\n\n";
  write_hall(out, scene.hall);
  out << '\n';
  if (!scene.objects.empty()) {
    flow_list(out, "objects", scene.objects, "");
    out << '\n';
  }
  write_robot(out, scene.robot);
  out << "\nroute:\n";
  RouteSpec rest = scene.route;
  rest.waypoints.clear();
  block_fields(out, rest, "  ");
  out << "  waypoints:\n";
  for (const WaypointSpec& w : scene.route.waypoints) out << "    - " << waypoint(w) << '\n';
  return out.str();
}

}  // namespace ctxmap::sim
