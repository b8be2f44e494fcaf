#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/io/carmen.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/io/true_trajectory.hpp"
#include "ctxmap/pipeline/config.hpp"
#include "ctxmap/pipeline/slam_stage.hpp"
#include "ctxmap/slam/input.hpp"

namespace ctxmap::app {

void register_slam(CLI::App& app) {
  struct Args {
    std::string recording, carmen, out, config, poses;
    bool oracle = false;
    int particles = -1;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "slam", "Geometric mapping: poses (particle-filter SLAM), point map GM, occupancy grid");
  auto* rec = cmd->add_option("--recording", args->recording, "ctxmap recording directory");
  auto* log =
      cmd->add_option("--carmen", args->carmen, "CARMEN log (FLASER / ROBOTLASER1 records)");
  rec->excludes(log);
  cmd->add_option("--out", args->out, "run directory to write")->required();
  cmd->add_option("--config", args->config, "pipeline configuration (sections slam and map)");
  cmd->add_option("--particles", args->particles, "override slam.particles");
  auto* poses = cmd->add_option(
      "--poses", args->poses, "skip SLAM: take poses from this file (poses.csv or 't x y theta')");
  auto* oracle =
      cmd->add_flag("--oracle", args->oracle, "skip SLAM: take the recording's ground-truth poses");
  poses->excludes(oracle);
  cmd->callback([args] {
    if (args->recording.empty() == args->carmen.empty())
      throw core::Error("give exactly one of --recording and --carmen");
    pipeline::PipelineConfig config;
    if (!args->config.empty()) config = pipeline::load_config(args->config);
    pipeline::SlamStageOptions options;
    options.slam = config.slam;
    options.grid = config.map;
    if (args->particles > 0) options.slam.particles = args->particles;
    std::vector<slam::LaserFrame> frames;
    if (!args->carmen.empty()) {
      const io::CarmenLog log = io::read_carmen(args->carmen);
      // Subsampled benchmark logs warn on most records (gaps): show a few and count the rest.
      constexpr std::size_t kShown = 5;
      for (std::size_t i = 0; i < std::min(kShown, log.warnings.size()); ++i)
        std::cerr << "ctxmap: warning: " << log.warnings[i] << '\n';
      if (log.warnings.size() > kShown)
        std::cerr << "ctxmap: warning: ... and " << log.warnings.size() - kShown
                  << " more (time going back, gaps between records; see docs/slam-data.md)\n";
      frames = slam::frames_from_carmen(log);
    } else {
      const io::Recording rec = io::Recording::open(args->recording);
      frames = slam::frames_from_recording(rec);
      if (core::Trajectory gt = io::true_trajectory(rec); !gt.empty())
        options.ground_truth = std::move(gt);
    }
    if (args->oracle) {
      if (!options.ground_truth)
        throw core::Error("--oracle needs a recording with ground-truth poses");
      options.source = pipeline::PoseSource::kOracle;
    } else if (!args->poses.empty()) {
      options.source = pipeline::PoseSource::kFile;
      options.poses_file = args->poses;
    }
    const pipeline::SlamStageSummary s = pipeline::run_slam_stage(frames, options, args->out);
    if (options.source == pipeline::PoseSource::kSlam)
      std::cout << fmt::format(
          "slam: {} scans, {} integrated, {} resamplings, {} rejected matches, {:.2f} s\n",
          s.frames, s.integrated, s.resamplings, s.rejected_matches, s.slam_wall_s);
    else
      std::cout << fmt::format("slam: poses from {} for {} scans\n", s.source, s.frames);
    std::cout << fmt::format(
        "map: {} GM points, {:.2f} s; wrote {}/{{poses.csv, gm_points.csv, map.yaml, map.pgm, "
        "map.png, slam_summary.json}}\n",
        s.gm_points, s.map_wall_s, args->out);
  });
}

}  // namespace ctxmap::app
