#pragma once
// clusters.json and cluster_metrics.json: the cluster stage's outputs, read by reasoning and
// fusion. One writer and one reader per format, with the format versions here.
//
// clusters.json (kClustersFormatVersion = 1):
//   {"format": "ctxmap-clusters", "format_version": 1, "backend", "iou_threshold", "resolution",
//    "clusters": [{"id", "members": [{"observation", "frame", "mask"}], "footprint_cells",
//                  "centroid": [x, y], "gt_instance", "footprint": [[cx, cy], ...]}, ...]}
//   footprint: cells (floor(x / resolution), floor(y / resolution)) of the members' points, map
//   frame; centroid: the mean of the members' points.
// cluster_metrics.json (kClusterMetricsFormatVersion = 1): "backend" and ClusterMetrics' fields.

#include <filesystem>
#include <string>
#include <vector>

#include "ctxmap/association/cluster_metrics.hpp"
#include "ctxmap/association/observation.hpp"

namespace ctxmap::association {

inline constexpr int kClustersFormatVersion = 1;
inline constexpr int kClusterMetricsFormatVersion = 1;

// What clusters.json records of the clustering that made it.
struct ClusterFileInfo {
  std::string backend;
  double iou_threshold = 0.0;
  double resolution = 0.0;  // footprint cell size [m]
};

// `observations`: the list the clusters' member ids index (for frame, mask and centroid).
// Atomic (temp file, then rename).
void write_clusters(const std::filesystem::path& path, const std::vector<Cluster>& clusters,
                    const std::vector<Observation>& observations, const ClusterFileInfo& info);
// clusters.json back: ids, member observation ids, gt_instance and footprint (when written);
// `info`, when given, receives backend, iou_threshold and resolution (which must be > 0). Errors
// name the file and the entry (clusters[i]).
std::vector<Cluster> read_clusters(const std::filesystem::path& path,
                                   ClusterFileInfo* info = nullptr);

void write_cluster_metrics(const std::filesystem::path& path, const std::string& backend,
                           const ClusterMetrics& metrics);
ClusterMetrics read_cluster_metrics(const std::filesystem::path& path);

}  // namespace ctxmap::association
