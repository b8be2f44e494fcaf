#include "ctxmap/fusion/map_io.hpp"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string_view>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/csv.hpp"

namespace ctxmap::fusion {
namespace {

using nlohmann::ordered_json;

constexpr core::Movability kMovabilities[] = {
    core::Movability::kUnknown, core::Movability::kImmovable, core::Movability::kMovable,
    core::Movability::kMobile};

ordered_json xy(const core::Vec2& p) {
  return ordered_json::array({p.x(), p.y()});
}

core::Vec2 read_xy(const ordered_json& j, const std::string& file, const std::string& field) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number())
    throw core::Error("expected [x, y]", {file, 0, field});
  return {j[0].get<double>(), j[1].get<double>()};
}

}  // namespace

std::vector<std::string> class_table(const std::vector<SemanticPoint>& points) {
  std::set<std::string> names;
  for (const SemanticPoint& p : points)
    if (p.class_name != kUnlabeled) names.insert(p.class_name);
  std::vector<std::string> table{kUnlabeled};
  table.insert(table.end(), names.begin(), names.end());
  return table;
}

void write_semantic_ply(const std::filesystem::path& path, const std::vector<SemanticPoint>& points,
                        const std::vector<std::string>& table) {
  std::map<std::string, int> id;
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (table[i].find_first_of("\r\n") != std::string::npos)
      throw core::Error("class name holds a line break", {path.string(), 0, "class"});
    id.emplace(table[i], static_cast<int>(i));
  }
  std::string out;
  out.reserve(64 * points.size() + 1024);
  out += "ply\nformat ascii 1.0\n";
  out += "comment ctxmap semantic map format_version " + std::to_string(kSemanticMapFormatVersion) +
         "\n";
  for (std::size_t i = 0; i < table.size(); ++i)
    out += "comment class " + std::to_string(i) + " " + table[i] + "\n";
  for (const core::Movability m : kMovabilities)
    out += "comment movability " + std::to_string(static_cast<int>(m)) + " " +
           std::string(core::to_string(m)) + "\n";
  out += "element vertex " + std::to_string(points.size()) + "\n";
  for (const char* name : {"x", "y", "z"}) out += std::string("property double ") + name + "\n";
  out += "property int class_id\nproperty int instance_id\nproperty uchar movability_id\n";
  out += "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  std::map<std::string, Rgb> colors;  // class_color hashes the name: once per class suffices
  for (const SemanticPoint& p : points) {
    auto it = id.find(p.class_name);
    if (it == id.end())
      throw core::Error("class '" + p.class_name + "' is not in the class table",
                        {path.string(), 0, "class_id"});
    auto c = colors.try_emplace(p.class_name, class_color(p.class_name)).first->second;
    out += io::format_double(p.p.x()) + " " + io::format_double(p.p.y()) + " 0 " +
           std::to_string(it->second) + " " + std::to_string(p.instance) + " " +
           std::to_string(static_cast<int>(p.movability)) + " " + std::to_string(c.r) + " " +
           std::to_string(c.g) + " " + std::to_string(c.b) + "\n";
  }
  io::write_file_atomic(path, out);
}

void write_semantic_csv(const std::filesystem::path& path,
                        const std::vector<SemanticPoint>& points) {
  std::string out = "x,y,class,instance,movability\n";
  out.reserve(48 * points.size() + out.size());
  for (const SemanticPoint& p : points) {
    std::string name;
    try {
      name = io::csv_escape(p.class_name);
    } catch (const std::invalid_argument&) {
      throw core::Error("class name holds a line break", {path.string(), 0, "class"});
    }
    out += io::format_double(p.p.x()) + "," + io::format_double(p.p.y()) + "," + name + "," +
           std::to_string(p.instance) + "," + std::string(core::to_string(p.movability)) + "\n";
  }
  io::write_file_atomic(path, out);
}

std::vector<SemanticPoint> read_semantic_csv(const std::filesystem::path& path) {
  io::CsvReader r(path);
  r.expect_header({"x", "y", "class", "instance", "movability"});
  std::vector<SemanticPoint> out;
  while (r.next()) {
    SemanticPoint p;
    p.p = {r.get_double(0), r.get_double(1)};
    p.class_name = r.get_string(2);
    p.instance = r.get_int(3);
    const auto m = core::parse_movability(r.cell(4));
    if (!m) r.fail(4, "unknown movability '" + r.cell(4) + "'");
    p.movability = *m;
    out.push_back(std::move(p));
  }
  return out;
}

void write_objects_json(const std::filesystem::path& path,
                        const std::vector<ObjectSummary>& objects) {
  ordered_json arr = ordered_json::array();
  for (const ObjectSummary& o : objects) {
    ordered_json poly = ordered_json::array();
    for (const core::Vec2& q : o.footprint_polygon) poly.push_back(xy(q));
    arr.push_back(
        {{"instance", o.instance},
         {"class", o.class_name},
         {"movability", std::string(core::to_string(o.movability))},
         {"explanation", o.explanation},
         {"centroid", xy(o.centroid)},
         {"footprint", poly},
         {"box", {{"center", xy(o.box.center)}, {"size", xy(o.box.size)}, {"yaw", o.box.yaw}}},
         {"points", o.points},
         {"views", o.views}});
  }
  const ordered_json doc = {
      {"format", "ctxmap-objects"}, {"format_version", kObjectsFormatVersion}, {"objects", arr}};
  io::write_file_atomic(path, doc.dump(2) + "\n");
}

std::vector<ObjectSummary> read_objects_json(const std::filesystem::path& path) {
  const std::string file = path.string();
  ordered_json doc;
  try {
    doc = ordered_json::parse(io::read_file(path));
  } catch (const ordered_json::parse_error& e) {
    throw core::Error(std::string("not valid JSON: ") + e.what(), {file, 0, ""});
  }
  if (!doc.is_object() || doc.value("format", "") != "ctxmap-objects")
    throw core::Error("not a ctxmap objects file", {file, 0, "format"});
  if (doc.value("format_version", 0) != kObjectsFormatVersion)
    throw core::Error(
        "unsupported format_version (expected " + std::to_string(kObjectsFormatVersion) + ")",
        {file, 0, "format_version"});
  if (!doc.contains("objects") || !doc["objects"].is_array())
    throw core::Error("missing the objects array", {file, 0, "objects"});
  std::vector<ObjectSummary> out;
  for (std::size_t i = 0; i < doc["objects"].size(); ++i) {
    const ordered_json& j = doc["objects"][i];
    const std::string at = "objects[" + std::to_string(i) + "]";
    try {
      ObjectSummary o;
      o.instance = j.at("instance").get<int>();
      o.class_name = j.at("class").get<std::string>();
      const auto m = core::parse_movability(j.at("movability").get<std::string>());
      if (!m) throw core::Error("unknown movability", {file, 0, at + ".movability"});
      o.movability = *m;
      o.explanation = j.at("explanation").get<std::string>();
      o.centroid = read_xy(j.at("centroid"), file, at + ".centroid");
      const ordered_json& poly = j.at("footprint");
      if (!poly.is_array()) throw core::Error("expected an array", {file, 0, at + ".footprint"});
      for (std::size_t k = 0; k < poly.size(); ++k)
        o.footprint_polygon.push_back(
            read_xy(poly[k], file, at + ".footprint[" + std::to_string(k) + "]"));
      const ordered_json& box = j.at("box");
      o.box.center = read_xy(box.at("center"), file, at + ".box.center");
      o.box.size = read_xy(box.at("size"), file, at + ".box.size");
      o.box.yaw = box.at("yaw").get<double>();
      o.points = j.at("points").get<int>();
      o.views = j.at("views").get<int>();
      out.push_back(std::move(o));
    } catch (const ordered_json::exception& e) {
      throw core::Error(std::string("missing or mistyped field: ") + e.what(), {file, 0, at});
    }
  }
  return out;
}

}  // namespace ctxmap::fusion
