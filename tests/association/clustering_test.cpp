#include "ctxmap/association/clustering.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "ctxmap/association/footprint.hpp"
#include "ctxmap/association/stray_points.hpp"
#include "ctxmap/core/config_fields.hpp"

namespace ctxmap::association {
namespace {

// With resolution 1 and no dilation, a point at a cell centre covers exactly that cell.
ClusteringConfig unit_config() {
  ClusteringConfig c;
  c.resolution = 1.0;
  c.dilation_cells = 0;
  c.min_points = 1;
  c.stray_gap = 0.0;  // points 1 m apart here: every one would be a group of its own
  return c;
}

// Observation covering cells [x0, x0 + w) x [0, h), one point per cell.
Observation rect_obs(int id, int x0, int w, int h = 1, int gt = -1) {
  Observation o;
  o.id = id;
  o.gt_instance = gt;
  for (int x = x0; x < x0 + w; ++x)
    for (int y = 0; y < h; ++y) o.points.emplace_back(x + 0.5, y + 0.5);
  return o;
}

std::vector<std::vector<int>> members(const std::vector<Cluster>& clusters) {
  std::vector<std::vector<int>> m;
  for (const auto& c : clusters) m.push_back(c.observations);
  return m;
}

TEST(Clustering, TransitiveThroughMiddle) {
  // A = cells 0..9, B = 5..14, C = 10..19: IoU(A,B) = IoU(B,C) = 5/15, IoU(A,C) = 0.
  std::vector<Observation> obs = {rect_obs(0, 0, 10), rect_obs(1, 5, 10), rect_obs(2, 10, 10)};
  ASSERT_GT(footprint_iou(make_footprint(obs[0].points, 1, 0), make_footprint(obs[1].points, 1, 0)),
            0.3);
  ASSERT_EQ(footprint_iou(make_footprint(obs[0].points, 1, 0), make_footprint(obs[2].points, 1, 0)),
            0.0);
  const auto clusters = cluster_observations(obs, unit_config());
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].id, 1);
  EXPECT_EQ(clusters[0].observations, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(clusters[0].footprint.size(), 20u);
}

TEST(Clustering, ThresholdIsStrict) {
  // B (3 cells) inside A (10 cells): IoU exactly 3/10.
  std::vector<Observation> obs = {rect_obs(0, 0, 10), rect_obs(1, 0, 3)};
  auto config = unit_config();
  config.merge_overlap = 1.0;  // the pairwise step alone
  EXPECT_EQ(cluster_observations(obs, config).size(), 2u);
  EXPECT_DOUBLE_EQ(footprint_iou(obs[0].footprint, obs[1].footprint), 0.3);
  config.iou_threshold = 0.29;
  EXPECT_EQ(cluster_observations(obs, config).size(), 1u);
}

// An object seen piece by piece: three views along one wall, each 4 cells long and sharing one
// cell with the next (IoU 1/7, below 0.3), and a 2-cell fragment with one cell in the third view
// (IoU 1/5). The merge step compares shared cells with the smaller region, smallest first.
TEST(Clustering, MergeStepJoinsFragmentsOfOneObject) {
  std::vector<Observation> obs = {rect_obs(0, 0, 4), rect_obs(1, 3, 4), rect_obs(2, 6, 4),
                                  rect_obs(3, 9, 2), rect_obs(4, 30, 4)};
  auto config = unit_config();
  config.merge_overlap = 1.0;
  EXPECT_EQ(cluster_observations(obs, config).size(), 5u);
  // The fragment shares 1/2 with view 2: not strictly above the default 0.5.
  config.merge_overlap = 0.5;
  EXPECT_EQ(cluster_observations(obs, config).size(), 5u);
  config.merge_overlap = 0.45;
  EXPECT_EQ(members(cluster_observations(obs, config)),
            (std::vector<std::vector<int>>{{0}, {1}, {2, 3}, {4}}));
  // Views 0 and 1 share 1/4; then {0, 1} (7 cells) and {2, 3} (5 cells) share 1/5.
  config.merge_overlap = 0.2;
  EXPECT_EQ(members(cluster_observations(obs, config)),
            (std::vector<std::vector<int>>{{0, 1}, {2, 3}, {4}}));
  config.merge_overlap = 0.15;
  EXPECT_EQ(members(cluster_observations(obs, config)),
            (std::vector<std::vector<int>>{{0, 1, 2, 3}, {4}}));
}

// Front and back face of a 3-cell-deep box, seen from either side: no cell in common, but the
// region behind each face (occluded_depth) holds the other.
TEST(Clustering, RegionsBehindFacesJoinOppositeViews) {
  Observation front = rect_obs(0, 0, 5), back = rect_obs(1, 0, 5);
  for (auto& p : back.points) p.y() += 3.0;  // cells y = 3
  front.viewpoint = core::Vec2(2.5, -10.0);  // looking +y at y = 0
  back.viewpoint = core::Vec2(2.5, 13.0);    // looking -y at y = 3
  std::vector<Observation> obs = {front, back};
  auto config = unit_config();
  config.occluded_depth = 0.0;
  EXPECT_EQ(cluster_observations(obs, config).size(), 2u);
  config.occluded_depth = 3.0;
  const auto joined = cluster_observations(obs, config);
  ASSERT_EQ(joined.size(), 1u);
  // The cluster's footprint is what was seen, not the regions.
  EXPECT_EQ(joined[0].footprint.size(), 10u);
  // A second box 5 cells further back is beyond the reach of the first one's region.
  Observation far = back;
  far.id = 2;
  for (auto& p : far.points) p.y() += 5.0;
  obs = {front, far};
  EXPECT_EQ(cluster_observations(obs, config).size(), 2u);
}

// A rack seen from two sides: its front (cells x 0..39, y 0) and its side (x 39, y 1..19) share
// one corner cell, far too little for the overlap steps.
std::vector<Observation> rack_views() {
  Observation front, side;
  front.id = 0;
  side.id = 1;
  for (int x = 0; x < 40; ++x) front.points.emplace_back(x + 0.5, 0.5);
  for (int y = 1; y < 20; ++y) side.points.emplace_back(39.5, y + 0.5);
  return {front, side};
}

FreeSpaceGrid grid_of(int width, int height, bool free) {
  FreeSpaceGrid g;
  g.resolution = 1.0;
  g.width = width;
  g.height = height;
  g.free.assign(static_cast<std::size_t>(width) * height, free ? 1 : 0);
  return g;
}

TEST(Clustering, FreeSpaceMergingJoinsFragmentsWithUnseenFloorBetween) {
  auto config = unit_config();
  config.max_object_width = 25.0;  // cells of 1 m here: a 40 x 20 "object" fits
  config.max_object_length = 45.0;
  std::vector<Observation> obs = rack_views();
  EXPECT_EQ(cluster_observations(obs, config).size(), 2u);  // no grid: no free-space step
  const FreeSpaceGrid unknown = grid_of(50, 30, false);
  EXPECT_EQ(cluster_observations(obs, config, &unknown).size(), 1u);
  // The floor between them seen free: two objects.
  const FreeSpaceGrid seen_free = grid_of(50, 30, true);
  EXPECT_EQ(cluster_observations(obs, config, &seen_free).size(), 2u);
  // The hull is the triangle (0, 0), (39, 0), (39, 19): sum over x = 0..39 of
  // floor(19 x / 39) + 1 = 401 cells, 342 outside the footprints. Free cells in the row y = 1
  // only: the triangle holds x = 3..38 of it, 36 cells, 10.5 %.
  FreeSpaceGrid some_free = unknown;
  for (int x = 0; x < 50; ++x) some_free.free[static_cast<std::size_t>(1) * 50 + x] = 1;
  config.max_free_fraction = 36.5 / 342.0;  // just above the share: still one object
  EXPECT_EQ(cluster_observations(obs, config, &some_free).size(), 1u);
  config.max_free_fraction = 35.5 / 342.0;
  EXPECT_EQ(cluster_observations(obs, config, &some_free).size(), 2u);
  // Too big for one object.
  config.max_free_fraction = 0.05;
  config.max_object_length = 30.0;
  EXPECT_EQ(cluster_observations(obs, config, &unknown).size(), 2u);
}

TEST(StrayPoints, DropsSmallAndFarGroups) {
  std::vector<core::Vec2> pts;
  for (int i = 0; i < 10; ++i) pts.emplace_back(0.1 * i, 0.0);       // the object: 10 points
  for (int i = 0; i < 4; ++i) pts.emplace_back(2.0 + 0.1 * i, 0.0);  // 4: kept at 0.3
  for (int i = 0; i < 2; ++i) pts.emplace_back(0.0, 1.0 + 0.1 * i);  // 2: too few
  for (int i = 0; i < 5; ++i) pts.emplace_back(9.0 + 0.1 * i, 0.0);  // 5, but 8.6 m away
  const auto kept = drop_stray_points(pts, 0.3, 0.3, 4.0);
  ASSERT_EQ(kept.size(), 14u);
  EXPECT_EQ(kept.front(), pts.front());
  EXPECT_EQ(kept.back(), pts[13]);
  EXPECT_EQ(drop_stray_points(pts, 0.3, 0.3, 0.0).size(), 19u);  // no reach limit
  EXPECT_EQ(drop_stray_points(pts, 0.0, 0.3, 4.0).size(), pts.size());
}

TEST(StrayPoints, GroupsLinkedByShortSteps) {
  // A chain of steps of 0.25 m is one group however long; a 0.35 m step starts another.
  const std::vector<core::Vec2> pts = {{0.0, 0.0}, {5.0, 0.0},  {0.25, 0.0}, {NAN, 0.0},
                                       {0.5, 0.0}, {5.35, 0.0}, {0.5, 0.25}};
  const auto groups = point_groups(pts, 0.3);
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0], (std::vector<std::size_t>{0, 2, 4, 6}));
  EXPECT_EQ(groups[1], (std::vector<std::size_t>{1}));
  EXPECT_EQ(groups[2], (std::vector<std::size_t>{5}));
  EXPECT_EQ(point_groups(pts, 0.4).size(), 2u);
  EXPECT_TRUE(point_groups({}, 0.3).empty());
}

TEST(MakeRegion, CellsBehindPointsAlongTheRay) {
  const std::vector<core::Vec2> pts = {{0.5, 0.5}};
  const Footprint fp = make_footprint(pts, 1.0, 0);
  // Seen from (0.5, -9.5): the ray goes +y; 2 m behind covers cells y = 0, 1, 2.
  EXPECT_EQ(make_region(fp, pts, core::Vec2(0.5, -9.5), 2.0, 1.0),
            (Footprint{cell_key(0, 0), cell_key(0, 1), cell_key(0, 2)}));
  // Unknown viewpoint or no depth: the footprint itself.
  EXPECT_EQ(make_region(fp, pts, core::Vec2(NAN, NAN), 2.0, 1.0), fp);
  EXPECT_EQ(make_region(fp, pts, core::Vec2(0.5, -9.5), 0.0, 1.0), fp);
}

// Empty masks give observations without points (or none at all): no cluster, no crash, also with
// a grid and non-finite points.
TEST(Clustering, EmptyAndDegenerateObservations) {
  std::vector<Observation> none;
  EXPECT_TRUE(cluster_observations(none, ClusteringConfig{}).empty());
  Observation empty, nan_only;
  nan_only.id = 1;
  nan_only.points = {core::Vec2(NAN, 1.0), core::Vec2(2.0, INFINITY)};
  nan_only.viewpoint = core::Vec2(0, 0);
  std::vector<Observation> obs = {empty, nan_only};
  const FreeSpaceGrid grid = grid_of(4, 4, false);
  ClusteringConfig config;
  config.min_points = 0;
  const auto clusters = cluster_observations(obs, config, &grid);
  for (const auto& c : clusters) EXPECT_TRUE(c.footprint.empty());
}

TEST(Clustering, MinPointsLeavesObservationsOut) {
  // The small one would bridge nothing; it must simply be in no cluster, and not be dropped.
  std::vector<Observation> obs = {rect_obs(0, 0, 10), rect_obs(1, 0, 4), rect_obs(2, 50, 10)};
  auto config = unit_config();
  config.min_points = 5;
  const auto clusters = cluster_observations(obs, config);
  EXPECT_EQ(members(clusters), (std::vector<std::vector<int>>{{0}, {2}}));
  EXPECT_EQ(obs.size(), 3u);
  EXPECT_EQ(obs[1].footprint.size(), 4u);  // still recomputed
}

TEST(Clustering, FootprintsRecomputedFromPoints) {
  std::vector<Observation> obs = {rect_obs(0, 0, 2)};
  obs[0].footprint = {cell_key(100, 100)};  // stale
  ClusteringConfig config = unit_config();
  config.dilation_cells = 1;
  cluster_observations(obs, config);
  EXPECT_EQ(obs[0].footprint, make_footprint(obs[0].points, 1.0, 1));
}

TEST(Clustering, GtInstanceByPointWeightedMajority) {
  // Instance 7 has one big observation (30 points), instance 3 two small ones (2 x 12 points).
  std::vector<Observation> obs = {rect_obs(0, 0, 10, 3, 7), rect_obs(1, 0, 6, 2, 3),
                                  rect_obs(2, 4, 6, 2, 3), rect_obs(3, 40, 5, 1, -1)};
  const auto clusters = cluster_observations(obs, unit_config());
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].observations, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(clusters[0].gt_instance, 7);
  EXPECT_EQ(clusters[1].gt_instance, -1);
}

TEST(Clustering, DeterministicUnderShuffle) {
  std::vector<Observation> obs;
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> shift(0, 3);
  for (int i = 0; i < 60; ++i)
    obs.push_back(rect_obs(i, (i % 6) * 30 + shift(rng), 10, 2, i % 6 + 1));
  ClusteringConfig config = unit_config();
  const auto reference = cluster_observations(obs, config);
  EXPECT_EQ(reference.size(), 6u);
  for (int trial = 0; trial < 5; ++trial) {
    std::shuffle(obs.begin(), obs.end(), rng);
    const auto clusters = cluster_observations(obs, config);
    ASSERT_EQ(clusters.size(), reference.size());
    for (std::size_t k = 0; k < clusters.size(); ++k) {
      EXPECT_EQ(clusters[k].id, static_cast<int>(k) + 1);
      EXPECT_EQ(clusters[k].observations, reference[k].observations);
      EXPECT_EQ(clusters[k].footprint, reference[k].footprint);
      EXPECT_EQ(clusters[k].gt_instance, reference[k].gt_instance);
    }
  }
}

TEST(Clustering, OrderedBySmallestMember) {
  // Ids deliberately not in list order.
  std::vector<Observation> obs = {rect_obs(5, 0, 10), rect_obs(2, 50, 10), rect_obs(9, 1, 10)};
  const auto clusters = cluster_observations(obs, unit_config());
  EXPECT_EQ(members(clusters), (std::vector<std::vector<int>>{{2}, {5, 9}}));
  EXPECT_EQ(clusters[1].id, 2);
}

TEST(OracleClusters, GroupsByInstance) {
  std::vector<Observation> obs = {rect_obs(0, 0, 5, 1, 2),   rect_obs(1, 90, 5, 1, 1),
                                  rect_obs(2, 50, 5, 1, 2),  rect_obs(3, 10, 5, 1, 0),
                                  rect_obs(4, 20, 5, 1, -1), rect_obs(5, 30, 2, 1, 1)};
  for (auto& o : obs) o.footprint = make_footprint(o.points, 1.0, 0);
  const auto clusters = oracle_clusters(obs, 3);
  EXPECT_EQ(members(clusters), (std::vector<std::vector<int>>{{0, 2}, {1}}));
  EXPECT_EQ(clusters[0].gt_instance, 2);
  EXPECT_EQ(clusters[1].gt_instance, 1);
  EXPECT_EQ(clusters[0].footprint.size(), 10u);
}

TEST(ClusteringConfig, DocumentedFields) {
  const std::string text = core::describe_defaults(ClusteringConfig{});
  EXPECT_NE(text.find("iou_threshold: 0.3"), std::string::npos) << text;
  EXPECT_NE(text.find("min_points: 5"), std::string::npos) << text;
  ClusteringConfig c;
  core::read_yaml(YAML::Load("{iou_threshold: 0.5, dilation_cells: 0}"), c, "test.yaml");
  EXPECT_EQ(c.iou_threshold, 0.5);
  EXPECT_EQ(c.dilation_cells, 0);
}

}  // namespace
}  // namespace ctxmap::association
