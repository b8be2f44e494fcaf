#pragma once
// Ground truth on the SLAM map: the recording's ground-truth objects brought into the map frame,
// and every map point labelled with the object it belongs to, so that the semantic map can be
// scored point by point (semantic_metrics.hpp).

#include <cstdint>
#include <string>
#include <unordered_set>
#include <vector>

#include "ctxmap/core/geometry.hpp"
#include "ctxmap/core/semantics.hpp"
#include "ctxmap/core/trajectory.hpp"
#include "ctxmap/io/recording.hpp"

namespace ctxmap::eval {

// The truth for one map point. Void points belong to no object (walls, floor, clutter nobody
// annotated) and are left out of every metric, as COCO's unlabeled pixels are.
struct GtPointLabel {
  bool void_point = true;
  int instance = 0;  // GtObject::id; 0 when void
  std::string class_name;
  core::Movability movability = core::Movability::kUnknown;
};

// The rigid transform taking world coordinates into the map frame, found by aligning the estimated
// trajectory (map frame) to the true one (world) by least squares over the positions; pose i of one
// is frame i of the other. Exactly the identity when both coincide (SLAM given the true poses).
// When the positions cannot fix a rotation (every pose at one spot), the first pair of poses,
// headings included, gives the transform. Throws core::Error on empty input or a size mismatch.
core::Pose2 map_from_world(const core::Trajectory& estimate_map,
                           const std::vector<core::Pose2>& truth_world);

// Labels each map point (map frame) with the ground-truth object whose footprint holds it.
//
// tolerance_m: a laser point lies on an object's surface, i.e. on its footprint's boundary, and
// SLAM drift, range noise and the footprint's own annotation error put it a few centimetres either
// side, so points up to tolerance_m outside a footprint still belong to it. The pipeline passes
// eval.tolerance_m (0.10 m covers the demo hall's noise, a few cm, while staying below the gap
// between neighbouring objects).
//
// Overlaps (a pallet on its pallet jack, a load on a forklift's forks, two objects closer than
// twice the tolerance): where the recording says what the laser hit (`hits`), the candidate object
// most beams ending within hit_radius_m of the point hit wins. Footprints alone cannot tell there:
// a carrier's footprint is the hull of forks, mast and body and holds its load, while the laser
// sees the load there and, through the gaps between a pallet's blocks, the carrier under it.
// Without hits near the point, the object the point lies deepest inside wins, or, for points
// outside all candidates, the nearest one; on an exact tie the lower id. Objects without a
// footprint use their ground-truth box projected to the floor; objects with neither are never
// assigned.
struct BeamHit {
  core::Vec2 p_world;  // beam endpoint
  int instance = 0;    // GtObject::id of the object the beam hit
};

std::vector<GtPointLabel> ground_truth_labels(const std::vector<core::Vec2>& map_points,
                                              const io::GroundTruth& gt,
                                              const core::Pose2& map_from_world, double tolerance_m,
                                              const std::vector<BeamHit>& hits = {},
                                              double hit_radius_m = 0.05);

// The beam hits that can change a label of ground_truth_labels(map_points, gt, map_from_world,
// tolerance_m, hits, hit_radius_m): those within the 3 x 3 hit cells around a map point with two
// or more candidate objects. Labels from only the hits it keeps are the same as from all of them,
// and a long route's hits run into the millions (tens of bytes each, plus their index), while
// points between touching objects are few.
class HitFilter {
 public:
  HitFilter(const std::vector<core::Vec2>& map_points, const io::GroundTruth& gt,
            const core::Pose2& map_from_world, double tolerance_m, double hit_radius_m = 0.05);
  bool any() const { return !cells_.empty(); }  // false: no hit matters
  bool keep(const core::Vec2& p_world) const;

 private:
  core::Pose2 map_from_world_;
  double radius_;
  std::unordered_set<std::int64_t> cells_;
};

}  // namespace ctxmap::eval
