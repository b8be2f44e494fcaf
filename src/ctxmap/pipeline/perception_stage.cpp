#include "ctxmap/pipeline/perception_stage.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>

#include "ctxmap/association/cluster_io.hpp"
#include "ctxmap/association/observation_io.hpp"
#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/core/progress.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/map_server.hpp"
#include "ctxmap/io/poses_csv.hpp"
#include "ctxmap/io/recording_layout.hpp"
#include "ctxmap/perception/correspondence.hpp"
#include "ctxmap/perception/laser_points.hpp"
#include "ctxmap/perception/map_points.hpp"
#include "ctxmap/perception/mask_io.hpp"
#include "ctxmap/perception/mask_points.hpp"
#include "ctxmap/perception/mask_quality.hpp"
#include "ctxmap/perception/see_over.hpp"
#include "ctxmap/pipeline/eval_stage.hpp"
#include "ctxmap/pipeline/ground_truth.hpp"
#include "ctxmap/slam/map_export.hpp"

namespace ctxmap::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct KeyframeResult {
  int frame = 0;
  // The masks as their file's text: full-size bitmaps of every keyframe held until the end would
  // cost hundreds of MB.
  std::string masks_json;
  int mask_count = 0;
  std::vector<association::Observation> observations;
  std::string correspondences_csv;
  std::optional<perception::MaskQuality> quality;
  perception::CorrespondenceStats before, after;
};

std::vector<perception::MapPoint> labelled_map_points(const io::Recording& rec,
                                                      const core::Trajectory& poses,
                                                      const fs::path& path, double tolerance_m) {
  std::vector<perception::MapPoint> out;
  std::vector<core::Vec2> xy;
  for (const auto& g : slam::read_gm_points(path)) {
    out.push_back({g.p, g.laser, -1});
    xy.push_back(g.p);
  }
  const auto& gt = rec.ground_truth();
  if (gt && gt->poses.size() == poses.size() && !poses.empty()) {
    const auto labels = label_map_points(rec, poses, xy, tolerance_m);
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i].gt_instance = labels[i].void_point ? 0 : labels[i].instance;
  }
  return out;
}

perception::MaskPointsConfig mask_points_config(const PerceptionConfig& config) {
  perception::MaskPointsConfig c;
  c.behind_object_margin = config.behind_object_margin;
  c.split = splits_masks(config);
  c.split_gap = config.split_gap;
  c.split_keep = config.split_keep;
  return c;
}

// What the stage needs of one keyframe, computed on its own (keyframes run in parallel).
struct KeyframeInputs {
  const io::Recording& rec;
  const perception::Segmenter& segmenter;
  const std::vector<perception::MapPoint>& map_points;
  const PerceptionConfig& config;
  bool has_gt_masks = false;
};

// The masks of keyframe f, against the ground-truth masks when given.
perception::FrameMasks segment_image(const KeyframeInputs& in, std::size_t f, const cv::Mat& gt,
                                     const std::vector<perception::ProjectedPoint>& projected,
                                     KeyframeResult& r) {
  const core::Calibration& calib = in.rec.calibration();
  const cv::Mat image = in.rec.load_image(f);
  // Recording::open checks image headers; this guards the pixel lookups against a file changed
  // since.
  if (image.cols != calib.camera.width || image.rows != calib.camera.height)
    throw core::Error(fmt::format("frame {}: the image is {}x{}, the camera calibration says {}x{}",
                                  in.rec.frames()[f].index, image.cols, image.rows,
                                  calib.camera.width, calib.camera.height));
  perception::FrameMasks masks;
  masks.frame = in.rec.frames()[f].index;
  masks.width = image.cols;
  masks.height = image.rows;
  masks.masks = in.segmenter.segment_frame({image, gt, &projected, &calib});
  if (!gt.empty())
    r.quality = perception::evaluate_mask_quality(masks.masks, gt, in.config.segmentation.min_area);
  return masks;
}

KeyframeResult process_keyframe(const KeyframeInputs& in, std::size_t f, const core::Pose2& pose) {
  KeyframeResult r;
  const core::Calibration& calib = in.rec.calibration();
  const PerceptionConfig& config = in.config;
  const cv::Mat gt = in.has_gt_masks ? in.rec.load_gt_mask(f) : cv::Mat();
  std::vector<perception::LaserPoint> points = perception::laser_points(in.rec, f);
  if (config.map_points)
    perception::append_map_points(in.map_points, pose, calib, config.map_points_range, points);
  // Before the masks: the laser-prompted segmenter prompts at the kept scan points.
  auto projected = perception::project_points(points, calib, config.projection);
  const perception::FrameMasks masks = segment_image(in, f, gt, projected, r);
  if (config.see_over_occluders)
    perception::see_over_occluders(projected, masks.masks, config.projection.depth_margin,
                                   sees_over_bare_masks(config));
  if (!gt.empty()) {
    // The correspondence figures are about the scan: map points carry no beam labels.
    std::vector<perception::ProjectedPoint> scan;
    for (const auto& p : projected)
      if (p.point.laser >= 0) scan.push_back(p);
    r.before = perception::correspondence_accuracy(scan, gt, calib.camera, false);
    r.after = perception::correspondence_accuracy(scan, gt, calib.camera, true);
  }
  const perception::MaskPoints joined = perception::points_in_masks(
      projected, masks.masks, calib, pose, in.map_points, config.behind_object_margin);
  const core::Vec2 viewpoint =
      pose.apply(core::Vec2(calib.base_to_camera.x, calib.base_to_camera.y));
  r.observations =
      perception::mask_observations(joined, masks.frame, viewpoint, mask_points_config(config));
  r.correspondences_csv = perception::correspondences_csv(projected, joined.first_mask);
  r.frame = masks.frame;
  r.mask_count = static_cast<int>(masks.masks.size());
  r.masks_json = perception::frame_masks_to_json(masks);
  return r;
}

// Writes the per-keyframe files, keyframes.csv, observations.json (ids numbered in keyframe order)
// and perception_metrics.json.
SegmentStageSummary write_segment_outputs(std::vector<KeyframeResult>& results,
                                          const core::Trajectory& kf_poses,
                                          const PerceptionConfig& config,
                                          const perception::SegmenterStats& segmenter_stats,
                                          const fs::path& run) {
  fs::create_directories(run / "masks");
  fs::create_directories(run / "correspondences");
  std::vector<association::Observation> observations;
  SegmentStageSummary s;
  std::vector<perception::MaskQuality> qualities;
  perception::CorrespondenceStats before, after;
  for (KeyframeResult& r : results) {
    const std::string stem = io::layout::frame_stem(r.frame);
    io::write_file_atomic(run / "masks" / (stem + ".json"), r.masks_json);
    io::write_file_atomic(run / "correspondences" / (stem + ".csv"), r.correspondences_csv);
    s.masks += r.mask_count;
    for (auto& o : r.observations) {
      o.id = static_cast<int>(observations.size());
      observations.push_back(std::move(o));
    }
    if (r.quality) qualities.push_back(*r.quality);
    before.points += r.before.points, before.agree += r.before.agree;
    after.points += r.after.points, after.agree += r.after.agree;
  }
  io::write_poses_csv(run / "keyframes.csv", kf_poses);
  association::write_observations(run / "observations.json", observations);
  s.keyframes = static_cast<int>(results.size());
  s.observations = static_cast<int>(observations.size());
  json metrics = {{"format", "ctxmap-perception-metrics"},
                  {"format_version", 1},
                  {"keyframes", s.keyframes},
                  {"masks", s.masks},
                  {"observations", s.observations},
                  {"segmenter", config.segmentation.backend}};
  s.segmenter = segmenter_stats;
  if (segmenter_stats.model) {
    const double images = std::max<long>(1, segmenter_stats.images);
    metrics["model"] = {{"prompts", config.segmentation.sam.prompts},
                        {"images", segmenter_stats.images},
                        {"encodes", segmenter_stats.encodes},
                        {"decodes", segmenter_stats.decodes},
                        {"decodes_per_image", segmenter_stats.decodes / images},
                        {"masks_per_image", s.masks / images},
                        {"encoder_s_per_image", segmenter_stats.encoder_s / images},
                        {"decoder_s_per_image", segmenter_stats.decoder_s / images},
                        {"segment_s_per_image", segmenter_stats.segment_s / images}};
  }
  if (!qualities.empty()) {
    s.mask_quality = perception::aggregate(qualities).mean_best_iou;
    s.correspondence_before = before.accuracy();
    s.correspondence_after = after.accuracy();
    metrics["mask_quality_mean_best_iou"] = *s.mask_quality;
    metrics["correspondence_accuracy_no_filter"] = *s.correspondence_before;
    metrics["correspondence_accuracy_filter"] = *s.correspondence_after;
  }
  io::write_file_atomic(run / "perception_metrics.json", metrics.dump(2) + "\n");
  return s;
}

}  // namespace

bool sees_over_bare_masks(const PerceptionConfig& config) {
  if (config.see_over_bare_masks == "auto") return config.segmentation.backend == "oracle";
  return config.see_over_bare_masks == "on";
}

bool splits_masks(const PerceptionConfig& config) {
  if (config.split_masks == "auto") return config.segmentation.backend == "graph";
  return config.split_masks == "on";
}

SegmentStageSummary run_segment_stage(const io::Recording& rec, const core::Trajectory& poses,
                                      const PerceptionConfig& config, const fs::path& run,
                                      double truth_tolerance_m) {
  const auto start = std::chrono::steady_clock::now();
  core::validate(config, "perception");
  if (poses.size() != rec.frames().size())
    throw core::Error(fmt::format("{} poses for {} frames", poses.size(), rec.frames().size()));
  const std::vector<std::size_t> keyframes =
      perception::select_keyframes(rec, poses, config.keyframes);
  const auto segmenter = perception::make_segmenter(config.segmentation);
  segmenter->check_image_size({rec.calibration().camera.width, rec.calibration().camera.height});
  std::vector<perception::MapPoint> map_points;
  if (config.map_points && fs::exists(run / "gm_points.csv"))
    map_points = labelled_map_points(rec, poses, run / "gm_points.csv", truth_tolerance_m);
  const KeyframeInputs in{rec, *segmenter, map_points, config,
                          rec.ground_truth() && rec.ground_truth()->has_masks};

  std::vector<KeyframeResult> results(keyframes.size());
  core::Progress progress("segment", keyframes.size(), "keyframes");
  tbb::parallel_for(std::size_t{0}, keyframes.size(), [&](std::size_t k) {
    results[k] = process_keyframe(in, keyframes[k], poses[keyframes[k]].pose);
    progress.tick();
  });
  progress.finish();

  core::Trajectory kf_poses;
  for (std::size_t f : keyframes) kf_poses.push_back(poses[f]);
  SegmentStageSummary s = write_segment_outputs(results, kf_poses, config, segmenter->stats(), run);
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

ClusterStageSummary run_cluster_stage(const AssociationConfig& config, const fs::path& run) {
  const auto start = std::chrono::steady_clock::now();
  core::validate(config, "association");
  std::vector<association::Observation> observations =
      association::read_observations(run / "observations.json");
  // The SLAM stage's occupancy grid, for free-space merging; without it that step is skipped.
  std::optional<association::FreeSpaceGrid> free_space;
  if (fs::exists(run / "map.yaml"))
    free_space = association::free_space_of(io::read_map_server(run / "map.yaml"));
  const std::vector<association::Cluster> clusters =
      config.backend == "oracle"
          ? association::oracle_clusters(observations, config.clustering)
          : association::cluster_observations(observations, config.clustering,
                                              free_space ? &*free_space : nullptr);
  association::write_clusters(
      run / "clusters.json", clusters, observations,
      {config.backend, config.clustering.iou_threshold, config.clustering.resolution});
  ClusterStageSummary s;
  s.observations = static_cast<int>(observations.size());
  s.clusters = static_cast<int>(clusters.size());
  bool labelled = false;
  for (const auto& o : observations) labelled = labelled || o.gt_instance >= 0;
  if (labelled) {
    s.metrics = association::cluster_metrics(clusters, observations);
    association::write_cluster_metrics(run / "cluster_metrics.json", config.backend, *s.metrics);
  }
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace ctxmap::pipeline
