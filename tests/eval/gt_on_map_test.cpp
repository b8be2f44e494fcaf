#include "ctxmap/eval/gt_on_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ctxmap/core/error.hpp"

namespace ctxmap::eval {
namespace {

// The pipeline's eval.tolerance_m default, which these cases were written against.
constexpr double kTolerance = 0.10;

core::Trajectory stamped(const std::vector<core::Pose2>& poses) {
  core::Trajectory t;
  for (std::size_t i = 0; i < poses.size(); ++i)
    t.push_back({static_cast<int>(i), static_cast<std::int64_t>(i) * 1'000'000'000, poses[i]});
  return t;
}

io::GtObject square(int id, std::string cls, double x0, double y0, double x1, double y1,
                    core::Movability m = core::Movability::kMovable) {
  io::GtObject o;
  o.id = id;
  o.class_name = std::move(cls);
  o.movability = m;
  o.footprint = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  return o;
}

const std::vector<core::Pose2> kTruth = {
    {0, 0, 0}, {1, 0, 0.1}, {2, 0.5, 0.3}, {2.5, 1.5, 1.2}, {2, 3, 2.0}};

TEST(MapFromWorld, IdentityIsExactWhenThePosesAreTheGroundTruth) {
  EXPECT_EQ(map_from_world(stamped(kTruth), kTruth), core::Pose2{});
}

TEST(MapFromWorld, RecoversARotatedAndTranslatedMapFrame) {
  const core::Pose2 m{1.5, -2.0, 0.7};  // world -> map
  std::vector<core::Pose2> estimate;
  for (const auto& p : kTruth) estimate.push_back(m * p);
  const core::Pose2 got = map_from_world(stamped(estimate), kTruth);
  EXPECT_NEAR(got.x, m.x, 1e-9);
  EXPECT_NEAR(got.y, m.y, 1e-9);
  EXPECT_NEAR(got.theta, m.theta, 1e-9);
}

TEST(MapFromWorld, TurningOnTheSpotUsesTheHeadings) {
  const core::Pose2 m{0.5, 0.25, -1.0};
  const std::vector<core::Pose2> truth = {{3, 4, 0.0}, {3, 4, 0.5}};
  std::vector<core::Pose2> estimate;
  for (const auto& p : truth) estimate.push_back(m * p);
  const core::Pose2 got = map_from_world(stamped(estimate), truth);
  EXPECT_NEAR(got.x, m.x, 1e-9);
  EXPECT_NEAR(got.y, m.y, 1e-9);
  EXPECT_NEAR(got.theta, m.theta, 1e-9);
}

TEST(MapFromWorld, RejectsEmptyAndMismatchedTrajectories) {
  EXPECT_THROW(map_from_world({}, {}), core::Error);
  EXPECT_THROW(map_from_world(stamped(kTruth), {kTruth[0]}), core::Error);
}

TEST(GroundTruthLabels, EdgeInsideToleranceAndBeyond) {
  io::GroundTruth gt;
  gt.objects = {square(7, "pallet", 0, 0, 1, 1)};
  // Inside; on the edge x = 1; 5 cm outside (within 0.10 m); 20 cm outside; far away.
  const std::vector<core::Vec2> pts = {{0.5, 0.5}, {1.0, 0.5}, {1.05, 0.5}, {1.2, 0.5}, {5, 5}};
  const auto labels = ground_truth_labels(pts, gt, core::Pose2{}, kTolerance);
  ASSERT_EQ(labels.size(), pts.size());
  for (int i = 0; i < 3; ++i) {
    EXPECT_FALSE(labels[i].void_point) << i;
    EXPECT_EQ(labels[i].instance, 7);
    EXPECT_EQ(labels[i].class_name, "pallet");
    EXPECT_EQ(labels[i].movability, core::Movability::kMovable);
  }
  EXPECT_TRUE(labels[3].void_point);
  EXPECT_EQ(labels[3].instance, 0);
  EXPECT_TRUE(labels[4].void_point);
  // A zero tolerance keeps the edge (distance 0) and drops the 5 cm point.
  const auto strict = ground_truth_labels(pts, gt, core::Pose2{}, 0.0);
  EXPECT_FALSE(strict[1].void_point);
  EXPECT_TRUE(strict[2].void_point);
}

TEST(GroundTruthLabels, FootprintsAreBroughtIntoTheMapFrame) {
  io::GroundTruth gt;
  gt.objects = {square(1, "rack", 0, 0, 1, 1, core::Movability::kImmovable)};
  // World (0.5, 0.5) rotated by 90 degrees is (-0.5, 0.5), then shifted by (10, 0).
  const core::Pose2 m{10, 0, std::numbers::pi / 2};
  const auto labels = ground_truth_labels({{9.5, 0.5}, {0.5, 0.5}}, gt, m, kTolerance);
  EXPECT_EQ(labels[0].instance, 1);
  EXPECT_TRUE(labels[1].void_point);
}

TEST(GroundTruthLabels, OverlapsGoToTheDeepestOrNearestObject) {
  io::GroundTruth gt;
  // 1 and 2 overlap on x in [1, 2]; 3 and 4 are 0.1 m apart, both within tolerance of the gap.
  gt.objects = {square(1, "pallet jack", 0, 0, 2, 2), square(2, "pallet", 1, 0, 3, 2),
                square(3, "box", 10, 0, 11, 1), square(4, "box", 11.1, 0, 12.1, 1)};
  const std::vector<core::Vec2> pts = {
      {1.2, 1.0},    // 0.8 deep in 1, 0.2 deep in 2 -> 1
      {1.9, 1.0},    // 0.1 deep in 1, 0.9 deep in 2 -> 2
      {11.03, 0.5},  // 0.03 outside 3, 0.07 outside 4 -> 3
      {11.08, 0.5},  // 0.08 outside 3, 0.02 outside 4 -> 4
      {10.5, 0.5},   // inside 3 beats 0.6 outside 4
  };
  const auto labels = ground_truth_labels(pts, gt, core::Pose2{}, kTolerance);
  EXPECT_EQ(labels[0].instance, 1);
  EXPECT_EQ(labels[1].instance, 2);
  EXPECT_EQ(labels[2].instance, 3);
  EXPECT_EQ(labels[3].instance, 4);
  EXPECT_EQ(labels[4].instance, 3);
}

TEST(GroundTruthLabels, BeamHitsSettleOverlaps) {
  io::GroundTruth gt;
  // A forklift's hull (1) holds its load (2) on x in [1, 2]; 3 stands alone.
  gt.objects = {square(1, "forklift", 0, 0, 2, 2), square(2, "pallet", 1, 0, 2, 2),
                square(3, "box", 10, 0, 11, 1)};
  const std::vector<core::Vec2> pts = {
      {1.2, 1.0},   // deeper in 1; two hits of 2, one of 1 nearby -> 2
      {1.5, 0.5},   // as deep in both (lower id: 1); one hit of each -> 1
      {1.8, 1.8},   // as deep in both; only a hit of 3 nearby, no candidate's -> 1
      {10.5, 0.5},  // one footprint: hits of 2 nearby do not matter -> 3
      {1.1, 1.5},   // deeper in 1; hit of 2 just beyond the radius -> 1
  };
  // The map frame is shifted by (1, 0): hits are in world coordinates and must move with it.
  const core::Pose2 map_from_world{1.0, 0.0, 0.0};
  std::vector<core::Vec2> map_pts;
  for (const auto& p : pts) map_pts.push_back(map_from_world.apply(p));
  const std::vector<BeamHit> hits = {
      {{1.21, 1.0}, 2},  {{1.2, 1.03}, 2},  {{1.19, 0.99}, 1},  // around point 0
      {{1.5, 0.52}, 1},  {{1.48, 0.5}, 2},                      // around point 1
      {{1.8, 1.79}, 3},                                         // around point 2
      {{10.5, 0.51}, 2}, {{10.49, 0.5}, 2},                     // around point 3
      {{1.1, 1.56}, 2},                                         // 0.06 from point 4
  };
  const auto labels = ground_truth_labels(map_pts, gt, map_from_world, 0.10, hits, 0.05);
  EXPECT_EQ(labels[0].instance, 2);
  EXPECT_EQ(labels[1].instance, 1);
  EXPECT_EQ(labels[2].instance, 1);
  EXPECT_EQ(labels[3].instance, 3);
  EXPECT_EQ(labels[4].instance, 1);
  EXPECT_THROW(ground_truth_labels(map_pts, gt, map_from_world, 0.10, hits, 0.0), core::Error);
}

// The filter drops the hits that cannot change a label (near points of one footprint, or near
// no point) and keeps those near points between touching objects: same labels, fewer hits.
TEST(GroundTruthLabels, HitFilterKeepsTheHitsThatDecide) {
  io::GroundTruth gt;
  gt.objects = {square(1, "forklift", 0, 0, 2, 2), square(2, "pallet", 1, 0, 2, 2),
                square(3, "box", 10, 0, 11, 1)};
  const core::Pose2 map_from_world{1.0, 0.0, 0.3};
  const std::vector<core::Vec2> pts = {{1.2, 1.0}, {1.5, 0.5}, {10.5, 0.5}, {0.5, 0.5}};
  std::vector<core::Vec2> map_pts;
  for (const auto& p : pts) map_pts.push_back(map_from_world.apply(p));
  const std::vector<BeamHit> hits = {
      {{1.21, 1.0}, 2},  {{1.2, 1.03}, 2}, {{1.19, 0.99}, 1},  // near point 0 (two candidates)
      {{1.5, 0.52}, 1},  {{1.48, 0.5}, 2},                     // near point 1 (two candidates)
      {{10.5, 0.51}, 2}, {{0.5, 0.52}, 2},                     // near points of one footprint
      {{5.0, 5.0}, 1},                                         // near no point
  };
  const HitFilter filter(map_pts, gt, map_from_world, 0.10, 0.05);
  ASSERT_TRUE(filter.any());
  std::vector<BeamHit> kept;
  for (const auto& h : hits)
    if (filter.keep(h.p_world)) kept.push_back(h);
  EXPECT_EQ(kept.size(), 5u);
  const auto all = ground_truth_labels(map_pts, gt, map_from_world, 0.10, hits, 0.05);
  const auto some = ground_truth_labels(map_pts, gt, map_from_world, 0.10, kept, 0.05);
  ASSERT_EQ(all.size(), some.size());
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i].instance, some[i].instance) << i;
  EXPECT_EQ(all[0].instance, 2);  // the hits decided it: the filter must have kept them
  // Points of single footprints only: no hit matters.
  EXPECT_FALSE(HitFilter({map_pts[2], map_pts[3]}, gt, map_from_world, 0.10, 0.05).any());
}

TEST(GroundTruthLabels, ObjectsWithoutFootprintUseTheirBox) {
  io::GroundTruth gt;
  io::GtObject o;
  o.id = 9;
  o.class_name = "cart";
  o.box_center = {5, 5, 0.5};
  o.box_size = {2, 1, 1};
  o.box_yaw = std::numbers::pi / 2;  // 1 m along x, 2 m along y
  gt.objects = {o};
  const auto labels = ground_truth_labels({{5.4, 5.9}, {5.9, 5.0}}, gt, core::Pose2{}, kTolerance);
  EXPECT_EQ(labels[0].instance, 9);
  EXPECT_TRUE(labels[1].void_point);
}

TEST(GroundTruthLabels, ManyPointsAndObjectsMatchTheBruteForceRule) {
  io::GroundTruth gt;
  for (int i = 0; i < 50; ++i) {
    const double x = (i % 10) * 3.0, y = (i / 10) * 3.0;
    gt.objects.push_back(square(i + 1, "box", x, y, x + 1.2, y + 0.8));
  }
  std::vector<core::Vec2> pts;
  for (int i = 0; i < 20000; ++i)
    pts.push_back({0.0031 + (i % 200) * 0.1517, 0.0047 + (i / 200) * 0.1517});
  const auto labels = ground_truth_labels(pts, gt, core::Pose2{}, kTolerance);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    int expected = 0;
    for (const auto& o : gt.objects) {
      const auto& a = o.footprint[0];
      const auto& b = o.footprint[2];
      const double dx = std::max({a.x() - pts[i].x(), 0.0, pts[i].x() - b.x()});
      const double dy = std::max({a.y() - pts[i].y(), 0.0, pts[i].y() - b.y()});
      if (std::hypot(dx, dy) <= 0.10) expected = o.id;  // boxes 1.8 m apart: never two
    }
    ASSERT_EQ(labels[i].instance, expected) << pts[i].transpose();
  }
}

}  // namespace
}  // namespace ctxmap::eval
