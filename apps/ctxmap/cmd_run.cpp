#include <fmt/format.h>

#include <iostream>

#include "commands.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/pipeline/config.hpp"
#include "ctxmap/pipeline/eval_stage.hpp"
#include "ctxmap/pipeline/run.hpp"
#include "ctxmap/pipeline/study.hpp"

namespace ctxmap::app {

namespace {

struct Args {
  std::string recording, bag, out, config, gt;
  bool oracle_poses = false, oracle_fusion = false;
  std::vector<std::string> backends;
};

void register_run_command(CLI::App& app) {
  auto args = std::make_shared<Args>();
  auto* run = app.add_subcommand(
      "run",
      "All stages in order (slam, segment, cluster, reason, fuse, eval); unchanged stages are "
      "skipped, so an interrupted run resumes. From a ROS bag (--bag), an import stage comes "
      "first and writes <out>/recording");
  auto* recording = run->add_option("--recording", args->recording, "recording directory");
  auto* bag = run->add_option("--bag", args->bag,
                              "ROS 2 bag (MCAP file, rosbag2 directory) or ROS 1 .bag instead of "
                              "a recording (docs/ros2.md; config section import)");
  recording->excludes(bag);
  bag->excludes(recording);
  run->add_option("--out", args->out, "run directory")->required();
  run->add_option("--config", args->config, "pipeline configuration (ctxmap config defaults)");
  run->add_flag("--oracle-poses", args->oracle_poses, "ground-truth poses instead of SLAM");
  run->add_flag("--oracle-fusion", args->oracle_fusion,
                "ground-truth instance assignment of the map points (keeps predicted attributes)");
  run->callback([args] {
    const pipeline::PipelineConfig config =
        args->config.empty() ? pipeline::PipelineConfig{} : pipeline::load_config(args->config);
    pipeline::RunOptions options;
    options.oracle_poses = args->oracle_poses;
    options.oracle_fusion = args->oracle_fusion;
    if (args->recording.empty() == args->bag.empty())
      throw core::Error("run: give --recording or --bag (one of them)");
    const auto reports = args->bag.empty()
                             ? pipeline::run_pipeline(args->recording, args->out, config, options)
                             : pipeline::run_pipeline_on_bag(args->bag, args->out, config, options);
    const std::string md = std::filesystem::path(args->out) / "metrics.md";
    if (std::filesystem::exists(md)) std::cout << "\n" << io::read_file(md);
    std::cout << fmt::format(
        "\nrun: wrote {0}/semantic_map.{{ply,csv,png}}, {0}/movability_map.png, {0}/objects.json, "
        "{0}/run_summary.json\n",
        args->out);
    // The map is written, but a stage whose work is not final must not pass for success.
    for (const auto& r : reports)
      if (!r.incomplete.empty())
        throw core::Error(
            fmt::format("stage {} is incomplete: {}; run the same command again to "
                        "retry what failed",
                        r.name, r.incomplete));
  });
}

void register_eval_and_study(CLI::App& app) {
  auto eargs = std::make_shared<Args>();
  auto* eval = app.add_subcommand(
      "eval", "Evaluate a run's semantic map against a recording's ground truth");
  eval->add_option("--run", eargs->out, "run directory (semantic_map.csv, poses.csv)")->required();
  eval->add_option("--gt", eargs->gt, "recording with ground truth")->required();
  eval->add_option("--config", eargs->config, "pipeline configuration (sections eval and map)");
  eval->callback([eargs] {
    const pipeline::PipelineConfig config =
        eargs->config.empty() ? pipeline::PipelineConfig{} : pipeline::load_config(eargs->config);
    const io::Recording rec = io::Recording::open(eargs->gt);
    pipeline::run_eval_stage(rec, config.eval, config.map, eargs->out);
    std::cout << io::read_file(std::filesystem::path(eargs->out) / "metrics.md");
  });

  auto sargs = std::make_shared<Args>();
  auto* study = app.add_subcommand(
      "study",
      "The paper's component analysis (Table II) and VLM study (Table I) on one recording");
  study->add_option("--recording", sargs->recording, "recording with ground truth")->required();
  study->add_option("--config", sargs->config, "pipeline configuration of the full pipeline row");
  study->add_option("--out", sargs->out, "study directory (one run directory per row)")
      ->default_val("study");
  study->add_option("--vlm", sargs->backends,
                    "backends for Table I (each with prompts direct and cot), e.g. oracle openai");
  study->callback([sargs] {
    const pipeline::PipelineConfig config =
        sargs->config.empty() ? pipeline::PipelineConfig{} : pipeline::load_config(sargs->config);
    const auto result = pipeline::run_study(sargs->recording, sargs->out, config, sargs->backends);
    std::cout << result.markdown
              << fmt::format("\nstudy: wrote {0}/study.md, {0}/table2.csv\n", sargs->out);
  });
}

}  // namespace

void register_run(CLI::App& app) {
  register_run_command(app);
  register_eval_and_study(app);
}

}  // namespace ctxmap::app
