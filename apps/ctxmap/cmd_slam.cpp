#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/io/carmen.hpp"
#include "ctxmap/io/poses_csv.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/pipeline/config.hpp"
#include "ctxmap/slam/input.hpp"
#include "ctxmap/slam/run_slam.hpp"

namespace ctxmap::app {

void register_slam(CLI::App& app) {
  struct Args {
    std::string recording, carmen, out, config;
    int particles = -1;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("slam", "Particle-filter SLAM: poses, point map GM, occupancy grid");
  auto* rec = cmd->add_option("--recording", args->recording, "ctxmap recording directory");
  auto* log = cmd->add_option("--carmen", args->carmen, "CARMEN log (FLASER / ROBOTLASER1)");
  rec->excludes(log);
  cmd->add_option("--out", args->out, "run directory to write")->required();
  cmd->add_option("--config", args->config, "pipeline configuration (its slam section)");
  cmd->add_option("--particles", args->particles, "override slam.particles");
  cmd->callback([args] {
    if (args->recording.empty() == args->carmen.empty())
      throw core::Error("give exactly one of --recording and --carmen");
    pipeline::PipelineConfig config;
    if (!args->config.empty()) config = pipeline::load_config(args->config);
    slam::SlamConfig sc = config.slam;
    if (args->particles > 0) sc.particles = args->particles;
    std::vector<slam::LaserFrame> frames;
    if (!args->carmen.empty()) {
      const io::CarmenLog log = io::read_carmen(args->carmen);
      for (const auto& w : log.warnings) std::cerr << "ctxmap: warning: " << w << '\n';
      frames = slam::frames_from_carmen(log);
    } else {
      frames = slam::frames_from_recording(io::Recording::open(args->recording));
    }
    const slam::SlamResult r = slam::run_slam(frames, sc);
    std::filesystem::create_directories(args->out);
    io::write_poses_csv(std::filesystem::path(args->out) / "poses.csv", r.trajectory);
    std::cout << fmt::format("slam: {} scans, {} integrated, {} resamplings, {} rejected matches, {:.2f} s wall\n",
                             r.stats.frames, r.stats.processed, r.stats.resamplings, r.stats.rejected_matches, r.wall_s);
  });
}

}  // namespace ctxmap::app
