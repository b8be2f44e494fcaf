#include "ctxmap/association/observation_io.hpp"

#include <nlohmann/json.hpp>
#include <string>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"

namespace ctxmap::association {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kFormat = "ctxmap-observations";

std::string entry(std::size_t i) {
  return "observations[" + std::to_string(i) + "]";
}

Observation observation_from_json(const json& o, const fs::path& path, std::size_t index) {
  Observation ob;
  ob.id = o.at("id").get<int>();
  ob.frame = o.at("frame").get<int>();
  ob.mask = o.at("mask").get<int>();
  ob.gt_instance = o.at("gt_instance").get<int>();
  if (o.contains("viewpoint"))
    ob.viewpoint =
        core::Vec2(o.at("viewpoint").at(0).get<double>(), o.at("viewpoint").at(1).get<double>());
  if (o.contains("columns")) {
    ob.columns = {o.at("columns").at(0).get<int>(), o.at("columns").at(1).get<int>()};
    if (ob.columns[0] < 0 || ob.columns[1] < ob.columns[0])
      throw core::Error(
          "observation " + std::to_string(ob.id) + ": columns must be 0 <= first <= last",
          {path.string(), 0, entry(index)});
  }
  for (const auto& p : o.at("points"))
    ob.points.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
  return ob;
}

}  // namespace

void write_observations(const fs::path& path, const std::vector<Observation>& obs) {
  json list = json::array();
  for (const auto& o : obs) {
    json pts = json::array();
    for (const auto& p : o.points) pts.push_back({p.x(), p.y()});
    json e = {{"id", o.id}, {"frame", o.frame}, {"mask", o.mask}, {"gt_instance", o.gt_instance}};
    if (o.viewpoint.allFinite()) e["viewpoint"] = {o.viewpoint.x(), o.viewpoint.y()};
    if (o.columns[0] >= 0) e["columns"] = {o.columns[0], o.columns[1]};
    e["points"] = std::move(pts);
    list.push_back(std::move(e));
  }
  const json doc = {
      {"format", kFormat}, {"format_version", kObservationsFormatVersion}, {"observations", list}};
  io::write_file_atomic(path, doc.dump() + "\n");
}

std::vector<Observation> read_observations(const fs::path& path) {
  json doc;
  try {
    doc = json::parse(io::read_file(path));
  } catch (const json::exception& e) {
    throw core::Error(std::string("not valid JSON: ") + e.what(), {path.string(), 0, ""});
  }
  // Version 1 had no viewpoints: its observations get regions equal to their footprints. Version
  // 2 had no pieces: every observation is a whole mask.
  const int version = doc.is_object() ? doc.value("format_version", 0) : 0;
  if (!doc.is_object() || doc.value("format", "") != kFormat || version < 1 ||
      version > kObservationsFormatVersion)
    throw core::Error("not a ctxmap-observations file of format_version 1 to " +
                          std::to_string(kObservationsFormatVersion),
                      {path.string(), 0, "format"});
  std::vector<Observation> out;
  try {
    for (const auto& o : doc.at("observations"))
      out.push_back(observation_from_json(o, path, out.size()));
  } catch (const json::exception& e) {
    throw core::Error(std::string("malformed observation: ") + e.what(),
                      {path.string(), 0, entry(out.size())});
  }
  return out;
}

}  // namespace ctxmap::association
