#include "ctxmap/association/cluster_io.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"

namespace ctxmap::association {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kClustersFormat = "ctxmap-clusters";
constexpr const char* kMetricsFormat = "ctxmap-cluster-metrics";

json parse_file(const fs::path& path, const char* format, int version) {
  json doc;
  try {
    doc = json::parse(io::read_file(path));
  } catch (const json::exception& e) {
    throw core::Error(std::string("not valid JSON: ") + e.what(), {path.string(), 0, ""});
  }
  if (!doc.is_object() || doc.value("format", "") != format ||
      doc.value("format_version", 0) != version)
    throw core::Error(
        std::string("not a ") + format + " file of format_version " + std::to_string(version),
        {path.string(), 0, "format"});
  return doc;
}

json cluster_to_json(const Cluster& c, const std::vector<Observation>& observations) {
  json members = json::array();
  core::Vec2 sum = core::Vec2::Zero();
  std::size_t n = 0;
  for (int id : c.observations) {
    const auto& o = observations.at(static_cast<std::size_t>(id));
    members.push_back({{"observation", id}, {"frame", o.frame}, {"mask", o.mask}});
    for (const auto& p : o.points) sum += p, ++n;
  }
  const core::Vec2 centroid = n ? core::Vec2(sum / double(n)) : core::Vec2::Zero();
  json cells = json::array();
  for (std::int64_t key : c.footprint) cells.push_back({cell_x(key), cell_y(key)});
  return {{"id", c.id},
          {"members", members},
          {"footprint_cells", c.footprint.size()},
          {"centroid", {centroid.x(), centroid.y()}},
          {"gt_instance", c.gt_instance},
          {"footprint", cells}};
}

Cluster cluster_from_json(const json& c) {
  Cluster cl;
  cl.id = c.at("id").get<int>();
  cl.gt_instance = c.value("gt_instance", -1);
  for (const auto& m : c.at("members")) cl.observations.push_back(m.at("observation").get<int>());
  if (c.contains("footprint"))
    for (const auto& cell : c.at("footprint"))
      cl.footprint.push_back(cell_key(cell.at(0).get<int>(), cell.at(1).get<int>()));
  std::sort(cl.footprint.begin(), cl.footprint.end());
  return cl;
}

}  // namespace

void write_clusters(const fs::path& path, const std::vector<Cluster>& clusters,
                    const std::vector<Observation>& observations, const ClusterFileInfo& info) {
  json list = json::array();
  for (const auto& c : clusters) list.push_back(cluster_to_json(c, observations));
  const json doc = {{"format", kClustersFormat},     {"format_version", kClustersFormatVersion},
                    {"backend", info.backend},       {"iou_threshold", info.iou_threshold},
                    {"resolution", info.resolution}, {"clusters", list}};
  io::write_file_atomic(path, doc.dump(2) + "\n");
}

std::vector<Cluster> read_clusters(const fs::path& path, ClusterFileInfo* info) {
  const json doc = parse_file(path, kClustersFormat, kClustersFormatVersion);
  if (info) {
    try {
      info->backend = doc.value("backend", "");
      info->iou_threshold = doc.value("iou_threshold", 0.0);
      info->resolution = doc.at("resolution").get<double>();
    } catch (const json::exception& e) {
      throw core::Error(std::string("malformed header: ") + e.what(),
                        {path.string(), 0, "resolution"});
    }
    // Footprint cells are meaningless without their size; no size is assumed.
    if (!(info->resolution > 0))
      throw core::Error("must be > 0 (the footprint cell size)", {path.string(), 0, "resolution"});
  }
  std::vector<Cluster> out;
  try {
    for (const auto& c : doc.at("clusters")) out.push_back(cluster_from_json(c));
  } catch (const json::exception& e) {
    throw core::Error(std::string("malformed cluster: ") + e.what(),
                      {path.string(), 0, "clusters[" + std::to_string(out.size()) + "]"});
  }
  return out;
}

void write_cluster_metrics(const fs::path& path, const std::string& backend,
                           const ClusterMetrics& m) {
  const json doc = {{"format", kMetricsFormat},
                    {"format_version", kClusterMetricsFormatVersion},
                    {"backend", backend},
                    {"purity", m.purity},
                    {"completeness", m.completeness},
                    {"clusters", m.clusters},
                    {"true_instances", m.true_instances},
                    {"instances_recovered", m.instances_recovered},
                    {"instances_exactly_one_cluster", m.instances_exactly_one_cluster},
                    {"instances_seen_twice", m.instances_seen_twice}};
  io::write_file_atomic(path, doc.dump(2) + "\n");
}

ClusterMetrics read_cluster_metrics(const fs::path& path) {
  const json doc = parse_file(path, kMetricsFormat, kClusterMetricsFormatVersion);
  const char* key = "";
  try {
    ClusterMetrics m;
    const auto get = [&](const char* k, auto& value) {
      key = k;
      value = doc.at(k).get<std::decay_t<decltype(value)>>();
    };
    get("purity", m.purity);
    get("completeness", m.completeness);
    get("clusters", m.clusters);
    get("true_instances", m.true_instances);
    get("instances_recovered", m.instances_recovered);
    get("instances_exactly_one_cluster", m.instances_exactly_one_cluster);
    get("instances_seen_twice", m.instances_seen_twice);
    return m;
  } catch (const json::exception& e) {
    throw core::Error(std::string("malformed cluster metrics: ") + e.what(),
                      {path.string(), 0, key});
  }
}

}  // namespace ctxmap::association
