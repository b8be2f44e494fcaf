#include "ctxmap/pipeline/ground_truth.hpp"

#include "ctxmap/core/error.hpp"
#include "ctxmap/perception/laser_points.hpp"

namespace ctxmap::pipeline {

std::vector<eval::BeamHit> beam_hits(const io::Recording& rec, const eval::HitFilter* filter) {
  std::vector<eval::BeamHit> hits;
  const auto& gt = rec.ground_truth();
  if (!gt || !gt->has_beams || gt->poses.size() != rec.frames().size()) return hits;
  for (std::size_t f = 0; f < rec.frames().size(); ++f) {
    const core::Pose2& pose = gt->poses[f];
    for (const auto& p : perception::laser_points(rec, f)) {
      if (p.gt_instance <= 0) continue;
      const core::Vec2 w = pose.apply(core::Vec2(p.p_base.x(), p.p_base.y()));
      if (!filter || filter->keep(w)) hits.push_back({w, p.gt_instance});
    }
  }
  return hits;
}

std::vector<eval::GtPointLabel> label_map_points(const io::Recording& rec,
                                                 const core::Trajectory& estimate,
                                                 const std::vector<core::Vec2>& points,
                                                 double tolerance_m) {
  const auto& gt = rec.ground_truth();
  if (!gt) throw core::Error("no ground truth", {rec.dir().string(), 0, ""});
  const core::Pose2 m = eval::map_from_world(estimate, gt->poses);
  // Only hits near points between touching objects can change a label: reading the rest would
  // hold every beam of the route that hit an object (hundreds of MB on a long route).
  const eval::HitFilter filter(points, *gt, m, tolerance_m);
  const std::vector<eval::BeamHit> hits =
      filter.any() ? beam_hits(rec, &filter) : std::vector<eval::BeamHit>{};
  return eval::ground_truth_labels(points, *gt, m, tolerance_m, hits);
}

}  // namespace ctxmap::pipeline
