#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/io/true_trajectory.hpp"
#include "ctxmap/pipeline/config.hpp"
#include "ctxmap/pipeline/perception_stage.hpp"
#include "ctxmap/pipeline/slam_stage.hpp"

namespace ctxmap::app {

namespace {

// Poses for every frame: the run's SLAM poses, or the recording's ground truth (the oracle).
core::Trajectory frame_poses(const io::Recording& rec, const std::filesystem::path& run,
                             bool oracle) {
  if (oracle) {
    if (!rec.ground_truth() || rec.ground_truth()->poses.empty())
      throw core::Error("--oracle-poses needs a recording with gt/poses.csv",
                        {rec.dir().string(), 0, ""});
    return io::true_trajectory(rec);
  }
  const auto path = run / "poses.csv";
  if (!std::filesystem::exists(path))
    throw core::Error(
        "no poses: run `ctxmap slam` into this run directory first, or pass --oracle-poses",
        {path.string(), 0, ""});
  return pipeline::recording_poses(rec, path);
}

}  // namespace

void register_perception(CLI::App& app) {
  struct Args {
    std::string recording, run, config;
    bool oracle_poses = false;
  };
  auto args = std::make_shared<Args>();
  auto* seg = app.add_subcommand(
      "segment", "Keyframes, instance masks, laser points projected into the images, observations");
  seg->add_option("--recording", args->recording, "recording directory")->required();
  seg->add_option(
         "--run", args->run,
         "run directory (reads poses.csv and, when there, gm_points.csv; writes the stage's files)")
      ->required();
  seg->add_option("--config", args->config,
                  "pipeline configuration (sections perception and eval.tolerance_m)");
  seg->add_flag("--oracle-poses", args->oracle_poses, "use the recording's ground-truth poses");
  seg->callback([args] {
    const pipeline::PipelineConfig config =
        args->config.empty() ? pipeline::PipelineConfig{} : pipeline::load_config(args->config);
    const io::Recording rec = io::Recording::open(args->recording);
    const auto poses = frame_poses(rec, args->run, args->oracle_poses);
    const auto s = pipeline::run_segment_stage(rec, poses, config.perception, args->run,
                                               config.eval.tolerance_m);
    std::cout << fmt::format("segment: {} keyframes, {} masks, {} observations, {:.1f} s\n",
                             s.keyframes, s.masks, s.observations, s.wall_s);
    if (s.mask_quality)
      std::cout << fmt::format(
          "  mask quality (mean best IoU) {:.3f}; correspondence {:.4f} without, {:.4f} with the "
          "overlap filter\n",
          *s.mask_quality, *s.correspondence_before, *s.correspondence_after);
  });

  auto cargs = std::make_shared<Args>();
  auto* clu = app.add_subcommand("cluster",
                                 "Group the observations of all keyframes into object instances");
  clu->add_option("--run", cargs->run, "run directory (reads observations.json)")->required();
  clu->add_option("--config", cargs->config, "pipeline configuration (section association)");
  clu->callback([cargs] {
    const pipeline::PipelineConfig config =
        cargs->config.empty() ? pipeline::PipelineConfig{} : pipeline::load_config(cargs->config);
    const auto s = pipeline::run_cluster_stage(config.association, cargs->run);
    std::cout << fmt::format("cluster: {} observations -> {} clusters, {:.2f} s\n", s.observations,
                             s.clusters, s.wall_s);
    if (s.metrics)
      std::cout << fmt::format(
          "  purity {:.3f}, completeness {:.3f}, {} of {} instances recovered, {} of {} seen twice "
          "are exactly one cluster\n",
          s.metrics->purity, s.metrics->completeness, s.metrics->instances_recovered,
          s.metrics->true_instances, s.metrics->instances_exactly_one_cluster,
          s.metrics->instances_seen_twice);
  });
}

}  // namespace ctxmap::app
