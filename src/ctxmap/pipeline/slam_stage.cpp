#include "ctxmap/pipeline/slam_stage.hpp"

#include <chrono>
#include <map>
#include <nlohmann/json.hpp>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/eval/trajectory_metrics.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/poses_csv.hpp"
#include "ctxmap/slam/map_export.hpp"
#include "ctxmap/slam/run_slam.hpp"
#include "ctxmap/viz/map_figure.hpp"

namespace ctxmap::pipeline {

namespace fs = std::filesystem;

core::Trajectory recording_poses(const io::Recording& rec, const fs::path& poses_file) {
  std::vector<slam::LaserFrame> frames(rec.frames().size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    frames[i].index = rec.frames()[i].index;
    frames[i].stamp_ns = rec.frames()[i].stamp_ns;
  }
  return poses_for_frames(frames, io::read_trajectory(poses_file), poses_file.string());
}

core::Trajectory poses_for_frames(const std::vector<slam::LaserFrame>& frames,
                                  const core::Trajectory& given, const std::string& name) {
  std::map<int, core::Pose2> by_index;
  for (const auto& p : given) by_index[p.index] = p.pose;
  bool all_indexed = true;
  for (const auto& f : frames) all_indexed = all_indexed && by_index.count(f.index);
  core::Trajectory out;
  out.reserve(frames.size());
  if (all_indexed) {
    for (const auto& f : frames) out.push_back({f.index, f.stamp_ns, by_index.at(f.index)});
    return out;
  }
  const eval::TimedTrajectory timed(given);
  for (const auto& f : frames) {
    const auto p = timed.at_ns(f.stamp_ns);
    if (!p)
      throw core::Error("no pose for frame " + std::to_string(f.index) + " (stamp " +
                            std::to_string(f.stamp_ns) + " ns is outside the file's time span)",
                        {name, 0, ""});
    out.push_back({f.index, f.stamp_ns, *p});
  }
  return out;
}

namespace {

// The stage's outputs, removed together when writing one of them fails: the run directory then
// holds all of them from one run or none.
const char* const kOutputs[] = {"poses.csv", "map.pgm",       "map.yaml",
                                "map.png",   "gm_points.csv", "slam_summary.json"};

core::Trajectory stage_poses(const std::vector<slam::LaserFrame>& frames,
                             const SlamStageOptions& options, SlamStageSummary& summary) {
  switch (options.source) {
    case PoseSource::kSlam: {
      const slam::SlamResult r = slam::run_slam(frames, options.slam);
      summary.source = "slam";
      summary.integrated = r.stats.processed;
      summary.resamplings = r.stats.resamplings;
      summary.rejected_matches = r.stats.rejected_matches;
      summary.slam_wall_s = r.wall_s;
      return r.trajectory;
    }
    case PoseSource::kFile:
      summary.source = "file:" + options.poses_file.string();
      return poses_for_frames(frames, io::read_trajectory(options.poses_file),
                              options.poses_file.string());
    case PoseSource::kOracle:
      if (!options.ground_truth)
        throw core::Error("the oracle needs a recording with gt/poses.csv");
      summary.source = "oracle";
      return poses_for_frames(frames, *options.ground_truth, "gt/poses.csv");
  }
  throw core::Error("unknown pose source");
}

// The figure compares with ground truth when there is one, else with raw odometry: either shows
// at a glance what mapping corrected.
cv::Mat map_figure(const std::vector<slam::LaserFrame>& frames, const SlamStageOptions& options,
                   const core::Trajectory& poses, const slam::OccupancyGrid& grid,
                   const std::string& source) {
  viz::MapFigureOptions fig;
  fig.title = "ctxmap map (" + source + ")";
  fig.path_label = options.source == PoseSource::kSlam ? "SLAM" : "poses";
  core::Trajectory second;
  if (options.ground_truth && options.source != PoseSource::kOracle) {
    // Ground truth lives in the world frame, the map in the frame of the first pose: draw the
    // truth anchored at the estimate's first pose so the two start together.
    second = poses_for_frames(frames, *options.ground_truth, "gt/poses.csv");
    const core::Pose2 anchor = poses.front().pose * second.front().pose.inverse();
    for (auto& p : second) p.pose = anchor * p.pose;
    fig.second_label = "ground truth";
  } else {
    for (const auto& f : frames) second.push_back({f.index, f.stamp_ns, f.odom});
    fig.second_label = "odometry";
  }
  return viz::render_map_figure(grid, poses, fig, &second);
}

std::string summary_json(const SlamStageSummary& summary, const SlamStageOptions& options) {
  const nlohmann::json j = {{"format", "ctxmap-slam-summary"},
                            {"format_version", 1},
                            {"source", summary.source},
                            {"frames", summary.frames},
                            {"integrated", summary.integrated},
                            {"resamplings", summary.resamplings},
                            {"rejected_matches", summary.rejected_matches},
                            {"particles", options.slam.particles},
                            {"gm_points", summary.gm_points},
                            {"slam_wall_s", summary.slam_wall_s},
                            {"map_wall_s", summary.map_wall_s}};
  return j.dump(2) + "\n";
}

}  // namespace

SlamStageSummary run_slam_stage(const std::vector<slam::LaserFrame>& frames,
                                const SlamStageOptions& options, const fs::path& out) {
  // A config built in code fails as a config file would, before any work.
  core::validate(options.slam, "slam");
  core::validate(options.grid, "map");
  if (frames.empty()) throw core::Error("no laser scans to map");
  SlamStageSummary summary;
  summary.frames = static_cast<int>(frames.size());

  // Everything is computed before the first byte is written, so a failure leaves no output.
  const core::Trajectory poses = stage_poses(frames, options, summary);
  const auto map_start = std::chrono::steady_clock::now();
  const slam::OccupancyGrid grid = slam::build_occupancy_grid(frames, poses, options.grid);
  const auto points = slam::occupied_points(grid);
  summary.gm_points = points.size();
  const cv::Mat figure = map_figure(frames, options, poses, grid, summary.source);
  summary.map_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - map_start).count();

  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec)
    throw core::Error("cannot create the run directory: " + ec.message(), {out.string(), 0, ""});
  try {
    io::write_poses_csv(out / "poses.csv", poses);
    slam::write_gm_points(out / "gm_points.csv", points);
    slam::write_occupancy_map(out / "map.yaml", grid);
    viz::write_png(out / "map.png", figure);
    io::write_file_atomic(out / "slam_summary.json", summary_json(summary, options));
  } catch (...) {
    for (const char* name : kOutputs) fs::remove(out / name, ec);
    throw;
  }
  return summary;
}

}  // namespace ctxmap::pipeline
