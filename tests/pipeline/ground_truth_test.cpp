#include "ctxmap/pipeline/ground_truth.hpp"

#include <gtest/gtest.h>

#include <map>

#include "ctxmap/perception/laser_points.hpp"
#include "ctxmap/pipeline/eval_stage.hpp"
#include "demo_recording.hpp"
#include "true_trajectory.hpp"

namespace ctxmap::pipeline {
namespace {

// The map's ground truth must say what the laser actually hit. The simulator records which object
// each beam hit; beam endpoints placed with the true poses are map points whose label should be
// that object, also where footprints overlap: the pallets on the pallet jack and on the forklift's
// forks lie inside their carriers' footprints.
TEST(LabelMapPoints, AgreeWithTheObjectEachBeamHit) {
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  ASSERT_TRUE(rec.ground_truth() && rec.ground_truth()->has_beams);
  std::vector<core::Vec2> points;
  std::vector<int> hit;
  for (std::size_t f = 0; f < rec.frames().size(); f += 5) {
    const core::Pose2& pose = rec.ground_truth()->poses[f];
    for (const auto& p : perception::laser_points(rec, f)) {
      if (p.gt_instance <= 0) continue;  // walls and misses: footprints say nothing about them
      points.push_back(pose.apply(core::Vec2(p.p_base.x(), p.p_base.y())));
      hit.push_back(p.gt_instance);
    }
  }
  ASSERT_GT(points.size(), 1000u);
  const auto labels = label_map_points(rec, ctxmap::testing::true_trajectory(rec), points,
                                       EvalStageConfig{}.tolerance_m);
  std::map<int, std::pair<int, int>> per_object;  // the beam's object -> (agreeing, all)
  for (std::size_t i = 0; i < points.size(); ++i) {
    auto& [agree, all] = per_object[hit[i]];
    ++all;
    if (labels[i].instance == hit[i]) ++agree;
  }
  EXPECT_EQ(per_object.size(), rec.ground_truth()->objects.size());
  for (const auto& [id, counts] : per_object)
    EXPECT_GE(static_cast<double>(counts.first) / counts.second, 0.95)
        << "object " << id << ": " << counts.first << " of " << counts.second
        << " beams that hit it are labelled with it on the map";
}

TEST(LabelMapPoints, BeamHitsAreTheBeamsThatHitAnObject) {
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  const auto hits = beam_hits(rec);
  ASSERT_FALSE(hits.empty());
  for (const auto& h : hits) EXPECT_GT(h.instance, 0);
}

}  // namespace
}  // namespace ctxmap::pipeline
