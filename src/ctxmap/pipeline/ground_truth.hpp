#pragma once
// The recording's ground truth on a run's map points, for the stages that need it (the segment
// stage's map points, oracle fusion, eval): one place that gathers what the laser hit and labels
// the points with it.

#include <vector>

#include "ctxmap/core/geometry.hpp"
#include "ctxmap/core/trajectory.hpp"
#include "ctxmap/eval/gt_on_map.hpp"
#include "ctxmap/io/recording.hpp"

namespace ctxmap::pipeline {

// Every beam endpoint of the recording that hit an object (gt beam id > 0), placed in the world
// with the true poses; empty when the recording has no beam ids or no true poses. With a filter,
// only the hits it keeps.
std::vector<eval::BeamHit> beam_hits(const io::Recording& rec,
                                     const eval::HitFilter* filter = nullptr);

// eval::ground_truth_labels for map points in the frame of `estimate` (the run's poses, one per
// recording frame), with the recording's beam hits settling overlapping footprints. tolerance_m:
// eval.tolerance_m, which every stage passes (one knob for what belongs to a true object).
std::vector<eval::GtPointLabel> label_map_points(const io::Recording& rec,
                                                 const core::Trajectory& estimate,
                                                 const std::vector<core::Vec2>& points,
                                                 double tolerance_m);

}  // namespace ctxmap::pipeline
