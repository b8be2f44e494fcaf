#include "ctxmap/association/clustering.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "ctxmap/association/footprint.hpp"
#include "ctxmap/core/config_fields.hpp"

namespace ctxmap::association {
namespace {

// With resolution 1 and no dilation, a point at a cell centre covers exactly that cell.
ClusteringConfig unit_config() {
  ClusteringConfig c;
  c.resolution = 1.0;
  c.dilation_cells = 0;
  c.min_points = 1;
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
  EXPECT_EQ(cluster_observations(obs, config).size(), 2u);
  EXPECT_DOUBLE_EQ(footprint_iou(obs[0].footprint, obs[1].footprint), 0.3);
  config.iou_threshold = 0.29;
  EXPECT_EQ(cluster_observations(obs, config).size(), 1u);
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
