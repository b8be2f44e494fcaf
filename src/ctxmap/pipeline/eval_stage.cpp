#include "ctxmap/pipeline/eval_stage.hpp"

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/eval/gt_on_map.hpp"
#include "ctxmap/eval/semantic_metrics.hpp"
#include "ctxmap/fusion/map_io.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/map_server.hpp"
#include "ctxmap/io/poses_csv.hpp"
#include "ctxmap/pipeline/ground_truth.hpp"
#include "ctxmap/viz/map_figure.hpp"
#include "ctxmap/viz/semantic_figure.hpp"

namespace ctxmap::pipeline {

namespace fs = std::filesystem;

EvalStageSummary run_eval_stage(const io::Recording& rec, const EvalStageConfig& config,
                                const fs::path& run) {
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
  io::write_file_atomic(run / "metrics.json", eval::to_json(m).dump(2) + "\n");
  io::write_file_atomic(run / "metrics.md", eval::to_markdown(m));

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
  return {eval::to_json(m)};
}

}  // namespace ctxmap::pipeline
