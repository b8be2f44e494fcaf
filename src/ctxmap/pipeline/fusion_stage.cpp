#include "ctxmap/pipeline/fusion_stage.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "ctxmap/association/cluster_io.hpp"
#include "ctxmap/association/footprint.hpp"
#include "ctxmap/association/observation_io.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/eval/semantic_metrics.hpp"
#include "ctxmap/fusion/fusion.hpp"
#include "ctxmap/fusion/map_io.hpp"
#include "ctxmap/fusion/merge.hpp"
#include "ctxmap/fusion/oracle_fusion.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/map_server.hpp"
#include "ctxmap/io/poses_csv.hpp"
#include "ctxmap/pipeline/eval_stage.hpp"
#include "ctxmap/pipeline/ground_truth.hpp"
#include "ctxmap/reasoning/record_io.hpp"
#include "ctxmap/slam/map_export.hpp"
#include "ctxmap/viz/map_figure.hpp"
#include "ctxmap/viz/semantic_figure.hpp"

namespace ctxmap::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The reasoning stage's answer for each cluster.
std::unordered_map<int, reasoning::ParsedAnswer> read_answers(const fs::path& path) {
  std::unordered_map<int, reasoning::ParsedAnswer> out;
  for (auto& r : reasoning::read_records(path)) out[r.cluster] = std::move(r.answer);
  return out;
}

bool same_class(const std::string& a, const std::string& b) {
  return eval::normalize_class(a) == eval::normalize_class(b);
}

// One object per cluster, with the reasoning stage's answer.
std::vector<fusion::ObjectLabel> cluster_objects(
    const std::vector<association::Cluster>& clusters,
    const std::unordered_map<int, reasoning::ParsedAnswer>& answers) {
  std::vector<fusion::ObjectLabel> objects;
  for (const auto& c : clusters) {
    fusion::ObjectLabel o;
    o.instance = c.id;
    if (const auto it = answers.find(c.id); it != answers.end()) {
      o.class_name = it->second.object_class;
      o.movability = it->second.movability;
      o.explanation = it->second.explanation;
    }
    o.views = static_cast<int>(c.observations.size());
    o.footprint = c.footprint;
    objects.push_back(std::move(o));
  }
  return objects;
}

// The observations by id, as clusters list them.
using ObservationIndex = std::unordered_map<int, const association::Observation*>;

ObservationIndex index_observations(const std::vector<association::Observation>& observations) {
  ObservationIndex by_id;
  for (const auto& o : observations) by_id[o.id] = &o;
  return by_id;
}

// For each cluster, how many of its observations had a point in each cell.
void count_cell_hits(std::vector<fusion::ObjectLabel>& objects,
                     const std::vector<association::Cluster>& clusters,
                     const ObservationIndex& by_id, double resolution) {
  for (std::size_t k = 0; k < clusters.size() && k < objects.size(); ++k) {
    std::map<std::int64_t, int> hits;
    for (int id : clusters[k].observations) {
      const auto it = by_id.find(id);
      if (it == by_id.end()) continue;
      for (const std::int64_t key : association::make_footprint(it->second->points, resolution, 0))
        ++hits[key];
    }
    objects[k].cell_hits.assign(hits.begin(), hits.end());
  }
}

// For each cluster, the (frame, mask) pairs whose pieces it holds.
std::vector<std::vector<std::pair<int, int>>> masks_of_pieces(
    const std::vector<association::Cluster>& clusters, const ObservationIndex& by_id) {
  std::vector<std::vector<std::pair<int, int>>> masks_of(clusters.size());
  for (std::size_t k = 0; k < clusters.size(); ++k)
    for (int id : clusters[k].observations)
      if (const auto it = by_id.find(id); it != by_id.end() && it->second->columns[0] >= 0)
        masks_of[k].emplace_back(it->second->frame, it->second->mask);
  return masks_of;
}

// For each cluster, the frames in which it was observed (sorted, unique).
std::vector<std::vector<int>> frames_of_clusters(const std::vector<association::Cluster>& clusters,
                                                 const ObservationIndex& by_id) {
  std::vector<std::vector<int>> frames(clusters.size());
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    for (int id : clusters[k].observations)
      if (const auto it = by_id.find(id); it != by_id.end()) frames[k].push_back(it->second->frame);
    std::sort(frames[k].begin(), frames[k].end());
    frames[k].erase(std::unique(frames[k].begin(), frames[k].end()), frames[k].end());
  }
  return frames;
}

// Oracle fusion: the ground truth of the GM points, in the run's map frame.
std::vector<fusion::PointTruth> point_truth(const io::Recording& oracle, const fs::path& run,
                                            const std::vector<core::Vec2>& gm, double tolerance_m) {
  const auto& gt = oracle.ground_truth();
  if (!gt || gt->poses.empty())
    throw core::Error("oracle fusion needs ground truth", {oracle.dir().string(), 0, ""});
  const core::Trajectory est = io::read_trajectory(run / "poses.csv");
  std::vector<fusion::PointTruth> out;
  for (const auto& l : label_map_points(oracle, est, gm, tolerance_m))
    out.push_back({l.void_point, l.instance, l.class_name, l.movability});
  return out;
}

void write_fuse_outputs(const fs::path& run, const std::vector<fusion::SemanticPoint>& points,
                        const std::vector<fusion::ObjectLabel>& objects, double resolution) {
  fusion::write_semantic_ply(run / "semantic_map.ply", points, fusion::class_table(points));
  fusion::write_semantic_csv(run / "semantic_map.csv", points);
  fusion::write_objects_json(run / "objects.json",
                             fusion::summarize_objects(points, objects, resolution));
  const io::MapServerMap grid = io::read_map_server(run / "map.yaml");
  viz::write_png(run / "semantic_map.png", viz::render_semantic_map(grid, points, {}));
  viz::write_png(run / "movability_map.png", viz::render_movability_map(grid, points, {}));
}

}  // namespace

FuseStageSummary run_fuse_stage(const FusionStageConfig& config,
                                const association::ClusteringConfig& clustering,
                                double truth_tolerance_m, const fs::path& run,
                                const io::Recording* oracle, bool truth_attributes) {
  const auto start = std::chrono::steady_clock::now();
  core::validate(config, "fusion");
  core::validate(clustering, "association");
  std::vector<core::Vec2> gm;
  for (const auto& p : slam::read_gm_points(run / "gm_points.csv")) gm.push_back(p.p);
  association::ClusterFileInfo info;
  const auto clusters = association::read_clusters(run / "clusters.json", &info);
  std::vector<fusion::ObjectLabel> objects =
      cluster_objects(clusters, read_answers(run / "reasoning.jsonl"));
  const fusion::CellOwner cell_owner = fusion::parse_cell_owner(config.cell_owner);
  std::vector<association::Observation> observations;
  if (config.merge_pieces || cell_owner != fusion::CellOwner::kViews)
    observations = association::read_observations(run / "observations.json");
  const ObservationIndex by_id = index_observations(observations);
  if (cell_owner != fusion::CellOwner::kViews)
    count_cell_hits(objects, clusters, by_id, info.resolution);
  fusion::MergeLimits limits;
  limits.pieces_share = config.merge_pieces_share;
  limits.max_width = clustering.max_object_width;
  limits.max_length = clustering.max_object_length;
  limits.resolution = info.resolution;
  if (config.merge_pieces)
    objects = fusion::merge_pieces(objects, masks_of_pieces(clusters, by_id),
                                   frames_of_clusters(clusters, by_id), same_class, limits);
  objects = fusion::merge_alike(std::move(objects), config.merge_alike_cells, same_class, limits);
  // The laser sees an object's faces from the keyframes only, the GM holds what all scans hit, and
  // objects are compact, so the parts between the faces seen are the object's too.
  if (config.fill_hull)
    for (auto& o : objects) o.footprint = association::hull_cells(o.footprint);
  std::vector<fusion::SemanticPoint> points =
      fusion::fuse(gm, objects, info.resolution, config.tolerance_cells, cell_owner);
  fusion::GrowConfig grow = config.grow;
  grow.max_width = clustering.max_object_width;
  grow.max_length = clustering.max_object_length;
  fusion::grow_into_unlabeled(points, grow);
  if (oracle)
    objects = fusion::impose_true_instances(
        points, point_truth(*oracle, run, gm, truth_tolerance_m), objects, truth_attributes);
  write_fuse_outputs(run, points, objects, info.resolution);

  FuseStageSummary s;
  s.points = points.size();
  for (const auto& p : points) s.labelled_points += p.instance > 0;
  s.objects = static_cast<int>(objects.size());
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace ctxmap::pipeline
