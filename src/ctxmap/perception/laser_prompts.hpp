#pragma once
// Prompts for a promptable segmenter from the laser: the scan already says where objects stand,
// so instead of SAM's 1,024-point grid the decoder is prompted at the projected scan points that
// survive the overlap filter, grouped along the scan into segments (one surface each), a few
// prompts per segment, and optionally a box prompt spanning the segment from the floor to a
// height.

#include <vector>

#include "ctxmap/core/calibration.hpp"
#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/perception/projection.hpp"
#include "ctxmap/perception/promptable_model.hpp"

namespace ctxmap::perception {

struct LaserPromptConfig {
  double segment_gap = 0.2;         // [m] neighbouring beams farther apart start a new segment
  int min_points = 1;               // segments with fewer kept points give no prompt
  int points_per_segment = 3;       // single-point prompts per segment, spread along it
  double max_segment_length = 3.0;  // [m] longer segments are cut into pieces this long
  bool box = false;                 // also one box prompt per segment
  double box_height = 2.0;          // [m above the floor] top of the box prompt's 3D extent
};

template <class V>
void visit_fields(V& v, LaserPromptConfig& c) {
  v.field("segment_gap", c.segment_gap,
          "[m] scan points of neighbouring beams farther apart than this (or with a dropped or "
          "invalid beam between them) start a new segment",
          core::above(0.0));
  v.field("min_points", c.min_points,
          "segments with fewer kept points are not prompted; 1: every surface the laser sees "
          "(a thin or far object may show only one or two kept points)",
          core::at_least(1));
  v.field("points_per_segment", c.points_per_segment,
          "single-point prompts per segment, at evenly spaced points along it", core::at_least(1));
  v.field("max_segment_length", c.max_segment_length,
          "[m] segments longer than this (a wall) are cut into pieces of at most this length, "
          "each prompted on its own",
          core::above(0.0));
  v.field("box", c.box,
          "also prompt one box per segment: the image extent of the segment's points from the "
          "floor up to box_height");
  v.field("box_height", c.box_height, "[m above the floor] top of the box prompt",
          core::above(0.0));
}

// A run of neighbouring scan points of one laser: indices into the projected points.
struct ScanSegment {
  int laser = 0;
  std::vector<int> points;  // ascending beam order
};

// Segments of the kept scan points (laser >= 0, kept) of one frame, per laser in beam order.
std::vector<ScanSegment> scan_segments(const std::vector<ProjectedPoint>& projected,
                                       const LaserPromptConfig& config);

// The prompts of those segments, in segment order: points_per_segment single-point prompts each
// (label 1), then its box prompt when config.box. calibration: to project the box's 3D corners.
std::vector<Prompt> laser_prompts(const std::vector<ProjectedPoint>& projected,
                                  const core::Calibration& calibration,
                                  const LaserPromptConfig& config);

}  // namespace ctxmap::perception
