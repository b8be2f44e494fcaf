#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <map>

#include "commands.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/eval/trajectory_metrics.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/carmen.hpp"
#include "ctxmap/io/poses_csv.hpp"

namespace ctxmap::app {

namespace {

struct TrajectoryEvalArgs {
  std::string estimate, reference, relations, json;
  double time_offset = 0.0;
  double rpe_delta_m = 1.0;
  int rpe_frames = 0;
  std::string match = "auto";
};

// A CARMEN log stands for its own odometry, so dead reckoning can be scored without first
// converting the log.
core::Trajectory load_trajectory(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".log" || ext == ".clf") return io::odometry_trajectory(io::read_carmen(path));
  return io::read_trajectory(path);
}

}  // namespace

void register_trajectory_eval(CLI::App& app) {
  auto args = std::make_shared<TrajectoryEvalArgs>();
  auto* cmd = app.add_subcommand(
      "trajectory-eval",
      "Score an estimated trajectory: Kuemmerle et al. relation metric (--relations) and ATE/RPE "
      "against a reference trajectory (--reference)");
  cmd->add_option("--estimate", args->estimate,
                  "estimated trajectory: poses.csv, 't x y theta' text, or a CARMEN .log/.clf "
                  "(its odometry)")
      ->required();
  cmd->add_option("--reference", args->reference, "reference trajectory (same formats)");
  cmd->add_option("--relations", args->relations, "relations file 't1 t2 dx dy dz roll pitch yaw'");
  cmd->add_option("--time-offset", args->time_offset,
                  "seconds subtracted from the relation times (Intel: 976052857.3977)");
  cmd->add_option("--json", args->json, "also write the metrics as JSON to this file");
  cmd->add_option("--rpe-delta", args->rpe_delta_m, "RPE step in metres of reference path")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--rpe-frames", args->rpe_frames, "RPE step in frames (overrides --rpe-delta)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--match", args->match, "pairing for ATE/RPE: auto, index or time")
      ->check(CLI::IsMember({"auto", "index", "time"}));
  cmd->callback([args] {
    if (args->reference.empty() && args->relations.empty())
      throw core::Error("trajectory-eval needs --reference, --relations or both");
    const core::Trajectory estimate = load_trajectory(args->estimate);
    if (estimate.empty()) throw core::Error("no poses in the estimate", {args->estimate, 0, ""});
    std::optional<core::Trajectory> reference;
    if (!args->reference.empty()) {
      reference = load_trajectory(args->reference);
      if (reference->empty())
        throw core::Error("no poses in the reference", {args->reference, 0, ""});
    }
    std::optional<std::vector<eval::Relation>> relations;
    if (!args->relations.empty()) {
      relations = eval::read_relations(args->relations, args->time_offset);
      if (relations->empty())
        throw core::Error("no relations in the file", {args->relations, 0, ""});
    }
    eval::EvaluationOptions options;
    const std::map<std::string, eval::Matching> modes = {{"auto", eval::Matching::kAuto},
                                                         {"index", eval::Matching::kIndex},
                                                         {"time", eval::Matching::kTime}};
    options.matching = modes.at(args->match);
    options.rpe.delta_m = args->rpe_delta_m;
    options.rpe.delta_frames = args->rpe_frames;
    const eval::TrajectoryEvaluation ev =
        eval::evaluate_trajectory(estimate, reference, relations, options);
    std::cout << eval::to_text(ev);
    if (!args->json.empty()) io::write_file_atomic(args->json, eval::to_json(ev));
  });
}

}  // namespace ctxmap::app
