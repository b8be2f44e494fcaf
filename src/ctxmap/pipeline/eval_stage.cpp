#include "ctxmap/pipeline/eval_stage.hpp"

#include <fmt/format.h>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/eval/gt_on_map.hpp"
#include "ctxmap/eval/instance_counts.hpp"
#include "ctxmap/eval/semantic_metrics.hpp"
#include "ctxmap/fusion/map_io.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/map_server.hpp"
#include "ctxmap/io/poses_csv.hpp"
#include "ctxmap/io/true_trajectory.hpp"
#include "ctxmap/pipeline/completeness.hpp"
#include "ctxmap/pipeline/ground_truth.hpp"
#include "ctxmap/viz/map_figure.hpp"
#include "ctxmap/viz/semantic_figure.hpp"

namespace ctxmap::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The figures the paper's three metrics do not give: instances merged and split, the trajectory's
// error, and map completeness (for the run's map and one from the true poses). A recording with
// true poses but no beam ids (an imported bag) gets no completeness, and metrics.json says why.
void add_map_figures(json& j, std::string& md, const io::Recording& rec,
                     const EvalStageConfig& config, const slam::OccupancyGridConfig& map,
                     const fs::path& run, const eval::InstanceCounts& instances) {
  j["instances"] = {{"gt", instances.gt},
                    {"predicted", instances.predicted},
                    {"merged", instances.merged},
                    {"split", instances.split},
                    {"merged_ids", instances.merged_ids},
                    {"split_ids", instances.split_ids}};
  md += fmt::format(
      "\n| Instances | True | Predicted | Merged | Split |\n|---|---:|---:|---:|---:|\n"
      "| count | {} | {} | {} | {} |\n",
      instances.gt, instances.predicted, instances.merged, instances.split);
  eval::AteMetrics ate;
  if (rec.ground_truth()->has_beams) {
    const CompletenessReport c = map_completeness(
        rec, run, map,
        {.cell_m = config.completeness_cell, .min_hits = config.completeness_min_hits});
    ate = c.ate;
    j["map_completeness"] = to_json(c);
    md += "\n" + to_markdown(c);
  } else {
    ate = eval::evaluate_ate(
        eval::match_poses(io::read_trajectory(run / "poses.csv"), io::true_trajectory(rec)));
    j["map_completeness"] = nullptr;
    j["map_completeness_skipped"] = "the recording has no ground-truth beam ids (gt/beams)";
  }
  j["trajectory"] = {{"ate_rmse", ate.rmse}, {"ate_max", ate.max}, {"matched", ate.matched}};
  md += fmt::format(
      "\n| Trajectory (rigid alignment) | ATE RMSE [m] | ATE max [m] |\n|---|---:|---:|\n"
      "| SLAM vs true poses | {:.3f} | {:.3f} |\n",
      ate.rmse, ate.max);
}

}  // namespace

EvalStageSummary run_eval_stage(const io::Recording& rec, const EvalStageConfig& config,
                                const slam::OccupancyGridConfig& map, const fs::path& run) {
  core::validate(config, "eval");
  const auto& gt = rec.ground_truth();
  if (!gt || gt->poses.empty())
    throw core::Error("evaluation needs a recording with ground truth (gt/)",
                      {rec.dir().string(), 0, ""});
  if (!fs::exists(run / "semantic_map.csv"))
    throw core::Error(
        "no semantic map: run `ctxmap run` (or the stages up to fusion) into it first",
        {(run / "semantic_map.csv").string(), 0, ""});
  const auto predicted = fusion::read_semantic_csv(run / "semantic_map.csv");
  std::vector<core::Vec2> points;
  points.reserve(predicted.size());
  for (const auto& p : predicted) points.push_back(p.p);
  const core::Trajectory est = io::read_trajectory(run / "poses.csv");
  const auto truth = label_map_points(rec, est, points, config.tolerance_m);
  const eval::SemanticMetrics m = eval::evaluate_semantic_map(predicted, truth, gt->objects);
  json metrics = eval::to_json(m);
  std::string md = eval::to_markdown(m);
  add_map_figures(metrics, md, rec, config, map, run,
                  eval::count_instances(predicted, truth, config.instance_min_share));

  // The truth drawn like a prediction, for the paper's Fig. 4 comparison.
  const std::vector<fusion::SemanticPoint> truth_points = eval::truth_as_points(predicted, truth);
  fusion::write_semantic_csv(run / "semantic_map_gt.csv", truth_points);
  viz::SemanticFigureOptions options;
  options.wrong_instances = eval::wrong_instances(predicted, truth, gt->objects);
  for (const auto& c : m.predicted_classes_absent_from_gt) options.absent_from_gt.insert(c);
  const io::MapServerMap grid = io::read_map_server(run / "map.yaml");
  viz::write_png(run / "semantic_map_vs_gt.png",
                 viz::side_by_side(viz::render_semantic_map(grid, predicted, options),
                                   viz::render_semantic_map(grid, truth_points, {}), "prediction",
                                   "ground truth"));
  viz::write_png(run / "movability_map_vs_gt.png",
                 viz::side_by_side(viz::render_movability_map(grid, predicted, options),
                                   viz::render_movability_map(grid, truth_points, {}), "prediction",
                                   "ground truth"));
  // The metrics last: a run whose figures failed has no metrics.json that looks complete.
  io::write_file_atomic(run / "metrics.json", metrics.dump(2) + "\n");
  io::write_file_atomic(run / "metrics.md", md);
  return {metrics};
}

}  // namespace ctxmap::pipeline
