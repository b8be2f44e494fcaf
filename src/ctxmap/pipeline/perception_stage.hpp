#pragma once
// Stages 2 and 3 of the pipeline: keyframes, instance masks, point-to-pixel projection with the
// overlap filter and per-mask observations (`segment`), then instance clustering (`cluster`). The
// algorithms live in perception/ and association/; these functions read inputs, call them and
// write the outputs.
// Run-directory artifacts (format_version 1 unless named):
//   keyframes.csv                  keyframes with their map poses (poses.csv columns)
//   masks/NNNNNN.json              masks of keyframe NNNNNN (RLE, box, area, score)
//   correspondences/NNNNNN.csv     laser,beam,u,v,depth,kept,mask (mask index or -1); rows with
//                                  laser -1 are map points the camera sees (beam = their row in
//                                  gm_points.csv), hidden map points are left out
//   observations.json              format_version 3 (association/observation_io.hpp): per mask or
//                                  piece of a mask: frame, mask, viewpoint, image columns of a
//                                  piece, kept laser points in the map frame
//   clusters.json                  clusters: members (frame, mask), footprint, centroid
//                                  (association/cluster_io.hpp)
//   cluster_metrics.json           clustering metrics against ground truth
//   perception_metrics.json        stage metrics against ground truth (when the recording has it);
//                                  with backend sam also "model": prompts, images, encodes,
//                                  decodes (per image), masks per image, encoder and decoder time

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ctxmap/association/cluster_metrics.hpp"
#include "ctxmap/association/clustering.hpp"
#include "ctxmap/association/observation.hpp"
#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/trajectory.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/perception/keyframes.hpp"
#include "ctxmap/perception/projection.hpp"
#include "ctxmap/perception/segmenter.hpp"

namespace ctxmap::pipeline {

struct PerceptionConfig {
  perception::KeyframeConfig keyframes;
  perception::ProjectionConfig projection;
  perception::SegmenterConfig segmentation;
  bool map_points = true;
  double map_points_range = 10.0;
  bool see_over_occluders = true;
  std::string see_over_bare_masks = "auto";  // auto | on | off
  double behind_object_margin = 1.5;
  std::string split_masks = "auto";  // auto | on | off
  double split_gap = 0.3;
  double split_keep = 0.3;
};

// Whether the segment stage splits masks into pieces under this config (split_masks).
bool splits_masks(const PerceptionConfig& config);
// Whether seeing over occluders also trusts masks that see nothing directly (see_over_bare_masks).
bool sees_over_bare_masks(const PerceptionConfig& config);

template <class V>
void visit_fields(V& v, PerceptionConfig& c) {
  v.section("keyframes", c.keyframes, "frame selection by motion");
  v.section("projection", c.projection, "laser points into the image, overlap filter");
  v.section("segmentation", c.segmentation, "class-agnostic instance masks");
  v.field("map_points", c.map_points,
          "project the SLAM point map (the run's gm_points.csv, when it has one) into every "
          "keyframe besides the keyframe's own scan: the laser sees an object's sides and back "
          "while the forward camera looks elsewhere, and the map remembers them, so the image can "
          "label what its own scan missed; map points go through the same overlap filter");
  v.field(
      "map_points_range", c.map_points_range,
      "[m] map points farther than this from the camera are not projected (masks of far objects "
      "are too coarse to label single points)",
      core::above(0.0));
  v.field("see_over_occluders", c.see_over_occluders,
          "a point the surface test hides is kept when its pixel lies in a mask that neither end "
          "of the hiding surface lies in and its depth lies within depth_margin of what that mask "
          "sees directly: the image shows another object than the occluder there, at the point's "
          "depth, so the camera looks over a low object (a box, a pallet) at it");
  v.choice("see_over_bare_masks", c.see_over_bare_masks, {"auto", "on", "off"},
           "see_over_occluders for a mask that sees nothing directly (the laser hits only the "
           "occluder: a charging station behind a pallet jack): its hidden points are kept when, "
           "going down the image from the point, the occluder's own mask is the first mask met, "
           "so the mask rises right behind the occluder's visible top; auto: on for the oracle's "
           "whole-object masks, off for the built-in segmenter, whose masks often cover only an "
           "occluder's upper part (a jack's handle above its base) and would let what stands "
           "behind the occluder through");
  v.field("behind_object_margin", c.behind_object_margin,
          "[m] a point does not join a mask whose object stands more than this in front of it: "
          "the mask reaches lower in the image, in the point's column, than the floor this far in "
          "front of the point (a wall seen past a mask's edge, the part of a pallet jack hidden "
          "under its load); <= 0 disables the test");
  v.choice("split_masks", c.split_masks, {"auto", "on", "off"},
           "a mask's points that fall apart in the map, into groups linked by steps up to "
           "split_gap, become one observation per group (pieces of the mask): a pallet jack and "
           "the load on it, two boxes in one mask, an object and the wall its mask bled onto; the "
           "reasoning stage shows each piece on its own and fusion joins the pieces it names "
           "alike (fusion.merge_pieces); auto: on for the built-in segmenter, whose colour "
           "regions often span objects, off for the oracle's whole-object masks");
  v.field("split_gap", c.split_gap,
          "[m] split_masks: points closer than this are one piece (as association.stray_gap); 0 "
          "keeps masks whole",
          core::at_least(0.0));
  v.field("split_keep", c.split_keep,
          "pieces with fewer than this fraction of the largest piece's points are strays and are "
          "dropped",
          core::in_range(0.0, 1.0));
}

struct AssociationConfig {
  std::string backend = "iou";  // iou | oracle
  association::ClusteringConfig clustering;
};

template <class V>
void visit_fields(V& v, AssociationConfig& c) {
  v.choice("backend", c.backend, {"iou", "oracle"},
           "iou: footprint IoU clustering; oracle: group by ground-truth instance");
  visit_fields(v, c.clustering);
}

struct SegmentStageSummary {
  int keyframes = 0;
  int masks = 0;
  int observations = 0;
  // Against ground truth, when the recording has it.
  std::optional<double> mask_quality;  // mean best IoU over visible instances
  std::optional<double> correspondence_before, correspondence_after;  // overlap filter off / on
  perception::SegmenterStats segmenter;  // encodes, decodes, model time (backend sam)
  double wall_s = 0.0;
};

struct ClusterStageSummary {
  int observations = 0;
  int clusters = 0;
  std::optional<association::ClusterMetrics> metrics;
  double wall_s = 0.0;
};

// poses: one per recording frame (row order), map frame. truth_tolerance_m (eval.tolerance_m):
// how far outside a ground-truth footprint a map point still belongs to it, for the map points'
// ground-truth labels (metrics only). Throws core::Error naming the key of an invalid config.
SegmentStageSummary run_segment_stage(const io::Recording& recording, const core::Trajectory& poses,
                                      const PerceptionConfig& config,
                                      const std::filesystem::path& run, double truth_tolerance_m);
// Reads run/observations.json, writes run/clusters.json (and metrics when labels are known).
ClusterStageSummary run_cluster_stage(const AssociationConfig& config,
                                      const std::filesystem::path& run);

}  // namespace ctxmap::pipeline
