#include "ctxmap/pipeline/fusion_stage.hpp"

#include <algorithm>
#include <chrono>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unordered_map>

#include "ctxmap/association/footprint.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/core/union_find.hpp"
#include "ctxmap/eval/gt_on_map.hpp"
#include "ctxmap/eval/semantic_metrics.hpp"
#include "ctxmap/fusion/fusion.hpp"
#include "ctxmap/fusion/map_io.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/map_server.hpp"
#include "ctxmap/io/poses_csv.hpp"
#include "ctxmap/pipeline/ground_truth.hpp"
#include "ctxmap/pipeline/perception_stage.hpp"
#include "ctxmap/slam/map_export.hpp"
#include "ctxmap/viz/map_figure.hpp"
#include "ctxmap/viz/semantic_figure.hpp"

namespace ctxmap::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Answer {
  std::string class_name = "unknown";
  core::Movability movability = core::Movability::kUnknown;
  std::string explanation;
};

std::unordered_map<int, Answer> read_answers(const fs::path& path) {
  std::unordered_map<int, Answer> out;
  std::istringstream in(io::read_file(path));
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.empty()) continue;
    try {
      const json r = json::parse(line);
      Answer a;
      a.class_name = r.at("object_class").get<std::string>();
      a.movability = core::parse_movability(r.at("movability").get<std::string>())
                         .value_or(core::Movability::kUnknown);
      a.explanation = r.value("short_explanation", "");
      out[r.at("cluster").get<int>()] = a;
    } catch (const std::exception& e) {
      throw core::Error(std::string("malformed reasoning record: ") + e.what(),
                        {path.string(), line_no, ""});
    }
  }
  return out;
}

bool named_alike(const fusion::ObjectLabel& a, const fusion::ObjectLabel& b) {
  return a.class_name != "unknown" &&
         eval::normalize_class(a.class_name) == eval::normalize_class(b.class_name);
}

// Each set of `sets` becomes one object: the smallest instance id, the views added up, the
// footprints united; ordered by instance.
std::vector<fusion::ObjectLabel> join_sets(const std::vector<fusion::ObjectLabel>& objects,
                                           core::UnionFind& sets) {
  std::map<std::size_t, fusion::ObjectLabel> merged;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    auto [it, fresh] = merged.try_emplace(sets.find(i), objects[i]);
    if (fresh) continue;
    fusion::ObjectLabel& m = it->second;
    m.instance = std::min(m.instance, objects[i].instance);
    m.views += objects[i].views;
    association::Footprint u;
    std::set_union(m.footprint.begin(), m.footprint.end(), objects[i].footprint.begin(),
                   objects[i].footprint.end(), std::back_inserter(u));
    m.footprint = std::move(u);
  }
  std::vector<fusion::ObjectLabel> out;
  for (auto& [root, o] : merged) out.push_back(std::move(o));
  std::sort(out.begin(), out.end(),
            [](const auto& a, const auto& b) { return a.instance < b.instance; });
  return out;
}

// Clusters the reasoning stage named alike whose footprints come within `reach` cells of each other
// are one object seen in pieces (a rack's two faces, a conveyor's two sides): the VLM's view of
// the whole object joins what the 2D footprints could not.
std::vector<fusion::ObjectLabel> merge_alike(std::vector<fusion::ObjectLabel> objects, int reach) {
  if (reach < 0 || objects.size() < 2) return objects;
  core::UnionFind sets(objects.size());
  std::unordered_map<std::int64_t, std::vector<std::size_t>> owners;
  for (std::size_t i = 0; i < objects.size(); ++i)
    for (auto key : objects[i].footprint) owners[key].push_back(i);
  for (std::size_t i = 0; i < objects.size(); ++i)
    for (auto key : objects[i].footprint)
      for (int dx = -reach; dx <= reach; ++dx)
        for (int dy = -reach; dy <= reach; ++dy) {
          const auto it = owners.find(
              association::cell_key(association::cell_x(key) + dx, association::cell_y(key) + dy));
          if (it == owners.end()) continue;
          for (std::size_t j : it->second)
            if (j != i && named_alike(objects[i], objects[j])) sets.unite(i, j);
        }
  return join_sets(objects, sets);
}

}  // namespace

std::vector<fusion::ObjectLabel> merge_pieces(
    const std::vector<fusion::ObjectLabel>& objects,
    const std::vector<std::vector<std::pair<int, int>>>& masks_of) {
  core::UnionFind sets(objects.size());
  std::map<std::pair<int, int>, std::vector<std::size_t>> holders;
  for (std::size_t i = 0; i < objects.size() && i < masks_of.size(); ++i)
    for (const auto& frame_mask : masks_of[i]) holders[frame_mask].push_back(i);
  for (const auto& [frame_mask, held_by] : holders)
    for (std::size_t a : held_by)
      for (std::size_t b : held_by)
        if (a < b && named_alike(objects[a], objects[b])) sets.unite(a, b);
  return join_sets(objects, sets);
}

FuseStageSummary run_fuse_stage(const FusionStageConfig& config, const fs::path& run,
                                const io::Recording* oracle, bool truth_attributes) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<core::Vec2> gm;
  for (const auto& p : slam::read_gm_points(run / "gm_points.csv")) gm.push_back(p.p);
  double resolution = 0.05;
  const auto clusters = read_clusters(run / "clusters.json", &resolution);
  const auto answers = read_answers(run / "reasoning.jsonl");
  std::vector<fusion::ObjectLabel> objects;
  for (const auto& c : clusters) {
    fusion::ObjectLabel o;
    o.instance = c.id;
    if (const auto it = answers.find(c.id); it != answers.end()) {
      o.class_name = it->second.class_name;
      o.movability = it->second.movability;
      o.explanation = it->second.explanation;
    }
    o.views = static_cast<int>(c.observations.size());
    o.footprint = c.footprint;
    objects.push_back(std::move(o));
  }
  if (config.merge_pieces) {
    // Which masks each cluster holds pieces of.
    const auto observations = read_observations(run / "observations.json");
    std::unordered_map<int, const association::Observation*> by_id;
    for (const auto& o : observations) by_id[o.id] = &o;
    std::vector<std::vector<std::pair<int, int>>> masks_of(clusters.size());
    for (std::size_t k = 0; k < clusters.size(); ++k)
      for (int id : clusters[k].observations)
        if (const auto it = by_id.find(id); it != by_id.end() && it->second->columns[0] >= 0)
          masks_of[k].emplace_back(it->second->frame, it->second->mask);
    objects = merge_pieces(objects, masks_of);
  }
  objects = merge_alike(std::move(objects), config.merge_alike_cells);
  // The laser sees an object's faces from the keyframes only, the GM holds what all scans hit, and
  // objects are compact, so the parts between the faces seen are the object's too.
  if (config.fill_hull)
    for (auto& o : objects) o.footprint = association::hull_cells(o.footprint);
  std::vector<fusion::SemanticPoint> points =
      fusion::fuse(gm, objects, resolution, config.tolerance_cells);
  fusion::grow_into_unlabeled(points, config.grow);

  if (oracle) {
    const auto& gt = oracle->ground_truth();
    if (!gt || gt->poses.empty())
      throw core::Error("oracle fusion needs ground truth", {oracle->dir().string(), 0, ""});
    const core::Trajectory est = io::read_trajectory(run / "poses.csv");
    const auto labels = label_map_points(*oracle, est, gm, config.oracle_tolerance_m);
    // Attributes for each true instance: the predicted object holding most of its points.
    std::map<int, std::map<int, int>> votes;
    for (std::size_t i = 0; i < points.size(); ++i)
      if (!labels[i].void_point && points[i].instance > 0)
        ++votes[labels[i].instance][points[i].instance];
    std::unordered_map<int, const fusion::ObjectLabel*> object_of;
    for (const auto& o : objects) object_of[o.instance] = &o;
    for (std::size_t i = 0; i < points.size(); ++i) {
      fusion::SemanticPoint& p = points[i];
      if (labels[i].void_point) {
        p = {p.p, fusion::kUnlabeled, 0, core::Movability::kUnknown};
        continue;
      }
      p.instance = labels[i].instance;
      p.class_name = "unknown";
      p.movability = core::Movability::kUnknown;
      if (truth_attributes) {
        p.class_name = labels[i].class_name;
        p.movability = labels[i].movability;
        continue;
      }
      const auto v = votes.find(labels[i].instance);
      if (v == votes.end()) continue;
      int best = 0, count = 0;
      for (const auto& [instance, n] : v->second)
        if (n > count) best = instance, count = n;
      p.class_name = object_of.at(best)->class_name;
      p.movability = object_of.at(best)->movability;
    }
    // Objects are the true instances now.
    std::map<int, fusion::ObjectLabel> by_instance;
    for (const auto& p : points) {
      if (p.instance <= 0) continue;
      auto& o = by_instance[p.instance];
      o.instance = p.instance;
      o.class_name = p.class_name;
      o.movability = p.movability;
    }
    objects.clear();
    for (auto& [id, o] : by_instance) objects.push_back(std::move(o));
  }

  fusion::write_semantic_ply(run / "semantic_map.ply", points, fusion::class_table(points));
  fusion::write_semantic_csv(run / "semantic_map.csv", points);
  fusion::write_objects_json(run / "objects.json",
                             fusion::summarize_objects(points, objects, resolution));
  const io::MapServerMap grid = io::read_map_server(run / "map.yaml");
  viz::write_png(run / "semantic_map.png", viz::render_semantic_map(grid, points, {}));
  viz::write_png(run / "movability_map.png", viz::render_movability_map(grid, points, {}));

  FuseStageSummary s;
  s.points = points.size();
  for (const auto& p : points) s.labelled_points += p.instance > 0;
  s.objects = static_cast<int>(objects.size());
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace ctxmap::pipeline
