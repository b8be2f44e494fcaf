#include "ctxmap/pipeline/completeness.hpp"

#include <fmt/format.h>

#include <map>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/poses_csv.hpp"
#include "ctxmap/io/recording_layout.hpp"
#include "ctxmap/io/true_trajectory.hpp"
#include "ctxmap/perception/laser_points.hpp"
#include "ctxmap/pipeline/slam_stage.hpp"
#include "ctxmap/slam/input.hpp"
#include "ctxmap/slam/map_export.hpp"

namespace ctxmap::pipeline {

namespace fs = std::filesystem;

namespace {

const io::GroundTruth& completeness_truth(const io::Recording& rec) {
  const auto& gt = rec.ground_truth();
  if (!gt || gt->poses.size() != rec.frames().size())
    throw core::Error("map completeness needs the true poses (one per frame)",
                      {(rec.dir() / io::layout::kGtPosesCsv).string(), 0, ""});
  if (!gt->has_beams)
    throw core::Error(
        "map completeness needs ground-truth beam ids (gt/beams/<laser>/*.beams); record with "
        "`ctxmap simulate`, which writes them",
        {(rec.dir() / io::layout::kGtBeamsDir).string(), 0, ""});
  return *gt;
}

void require_file(const fs::path& path, const char* what) {
  if (!fs::is_regular_file(path))
    throw core::Error(std::string("map completeness needs ") + what, {path.string(), 0, ""});
}

}  // namespace

eval::ObjectCellCounter object_cells(const io::Recording& rec, double cell_m) {
  const io::GroundTruth& gt = completeness_truth(rec);
  eval::ObjectCellCounter counter(cell_m);
  for (std::size_t f = 0; f < rec.frames().size(); ++f) {
    const core::Pose2& pose = gt.poses[f];
    for (const auto& p : perception::laser_points(rec, f))
      counter.add(p.gt_instance, pose.apply(core::Vec2(p.p_base.x(), p.p_base.y())));
  }
  return counter;
}

std::vector<core::Vec2> true_pose_gm(const io::Recording& rec,
                                     const slam::OccupancyGridConfig& map) {
  core::validate(map, "map");
  const auto frames = slam::frames_from_recording(rec);
  if (frames.empty()) throw core::Error("no laser scans to map", {rec.dir().string(), 0, ""});
  const core::Trajectory poses = poses_for_frames(frames, io::true_trajectory(rec), "gt/poses.csv");
  const auto gm = slam::occupied_points(slam::build_occupancy_grid(frames, poses, map));
  std::vector<core::Vec2> points;
  points.reserve(gm.size());
  for (const auto& p : gm) points.push_back(p.p);
  return points;
}

CompletenessReport map_completeness(const io::Recording& rec, const fs::path& run,
                                    const slam::OccupancyGridConfig& map,
                                    const eval::CompletenessOptions& options) {
  const io::GroundTruth& gt = completeness_truth(rec);
  require_file(run / "poses.csv", "the run's poses (poses.csv)");
  require_file(run / "gm_points.csv", "the run's point map (gm_points.csv)");
  CompletenessReport r;
  r.ate = eval::evaluate_ate(
      eval::match_poses(io::read_trajectory(run / "poses.csv"), io::true_trajectory(rec)));
  std::vector<core::Vec2> run_gm;
  for (const auto& p : slam::read_gm_points(run / "gm_points.csv"))
    run_gm.push_back(r.ate.alignment.apply(p.p));
  r.run_gm_points = run_gm.size();

  const eval::ObjectCellCounter counter = object_cells(rec, options.cell_m);
  r.beams = counter.beams();
  r.run_map = eval::evaluate_completeness(counter, run_gm, gt.objects, options.min_hits);
  const auto true_gm = true_pose_gm(rec, map);
  r.true_pose_gm_points = true_gm.size();
  r.true_pose_map = eval::evaluate_completeness(counter, true_gm, gt.objects, options.min_hits);
  return r;
}

nlohmann::json to_json(const CompletenessReport& r) {
  nlohmann::json j = eval::to_json(r.run_map, true);
  j["gm_points"] = r.run_gm_points;
  j["beams"] = r.beams;
  j["true_pose_map"] = eval::to_json(r.true_pose_map, false);
  j["true_pose_map"]["gm_points"] = r.true_pose_gm_points;
  return j;
}

std::string to_text(const CompletenessReport& r) {
  return fmt::format("map completeness, run's map ({} GM points, ATE rmse {:.3f} m):\n{}",
                     r.run_gm_points, r.ate.rmse, eval::to_text(r.run_map)) +
         fmt::format("map completeness, map from the true poses ({} GM points):\n{}",
                     r.true_pose_gm_points, eval::to_text(r.true_pose_map));
}

std::string to_markdown(const CompletenessReport& r) {
  const auto pct = [](double v) { return fmt::format("{:.2f}", 100.0 * v); };
  std::string s = "| Map completeness | Run's map | Map from the true poses |\n|---|---:|---:|\n";
  s += fmt::format("| overall | {} ({} cells) | {} ({} cells) |\n", pct(r.run_map.overall),
                   r.run_map.cells, pct(r.true_pose_map.overall), r.true_pose_map.cells);
  std::map<std::string, const eval::ClassCompleteness*> truth;
  for (const auto& c : r.true_pose_map.classes) truth[c.name] = &c;
  for (const auto& c : r.run_map.classes) {
    const auto it = truth.find(c.name);
    s += fmt::format("| {} ({} objects) | {} | {} |\n", c.name, c.objects, pct(c.completeness),
                     it == truth.end() ? std::string("-") : pct(it->second->completeness));
  }
  const auto worst = eval::worst_objects(r.run_map, 10);
  if (worst.empty()) return s;
  s += "\n| Least complete objects (run's map) | Class | Completeness | Cells "
       "|\n|---|---|---:|---:|\n";
  for (const auto& o : worst)
    s += fmt::format("| {} ({}) | {} | {} | {} |\n", o.name, o.id, o.class_name,
                     pct(o.completeness), o.cells);
  return s;
}

}  // namespace ctxmap::pipeline
