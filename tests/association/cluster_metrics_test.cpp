#include "ctxmap/association/cluster_metrics.hpp"

#include <gtest/gtest.h>

#include "ctxmap/core/error.hpp"

namespace ctxmap::association {
namespace {

// Observation `id` from frame `id`, so each one is a separate sighting.
Observation obs(int id, int gt, int points) {
  Observation o;
  o.id = id;
  o.frame = id;
  o.gt_instance = gt;
  o.points.assign(static_cast<std::size_t>(points), core::Vec2(0, 0));
  return o;
}

Cluster cluster(int id, std::vector<int> members) {
  Cluster c;
  c.id = id;
  c.observations = std::move(members);
  return c;
}

TEST(ClusterMetrics, HandMadeCase) {
  // Instance 1: obs 0,1,2 (10 points each). Instance 2: obs 3,4 (20 each). Structure: obs 5 (15).
  // Instance 3: obs 6 (5), left in no cluster. Unknown: obs 7 (50).
  const std::vector<Observation> observations = {obs(0, 1, 10), obs(1, 1, 10), obs(2, 1, 10),
                                                 obs(3, 2, 20), obs(4, 2, 20), obs(5, 0, 15),
                                                 obs(6, 3, 5),  obs(7, -1, 50)};
  // Cluster 1: {0, 1, 5, 7}: majority 1 (20 points) of 35 labelled; the unknown 50 are ignored.
  // Cluster 2: {2, 3, 4}: majority 2 (40) of 50.
  const std::vector<Cluster> clusters = {cluster(1, {0, 1, 5, 7}), cluster(2, {2, 3, 4})};
  const ClusterMetrics m = cluster_metrics(clusters, observations);
  EXPECT_DOUBLE_EQ(m.purity, (20.0 + 40.0) / (35.0 + 50.0));
  // Instance 1: 2/3, instance 2: 2/2, instance 3: 0/1.
  EXPECT_DOUBLE_EQ(m.completeness, (2.0 / 3.0 + 1.0 + 0.0) / 3.0);
  EXPECT_EQ(m.clusters, 2);
  EXPECT_EQ(m.true_instances, 3);
  EXPECT_EQ(m.instances_recovered, 2);
  EXPECT_EQ(m.instances_seen_twice, 2);
  EXPECT_EQ(m.instances_exactly_one_cluster, 1);  // only instance 2
}

TEST(ClusterMetrics, SeenTwiceCountsFramesOfClusteredObservations) {
  // Instance 1: two masks of frame 0 in one cluster, and a too-small sighting in frame 1 in no
  // cluster: seen in one frame only as far as clustering goes. Instance 2: frames 2 and 3, one
  // cluster, plus a small unclustered one, which does not spoil "exactly one cluster".
  std::vector<Observation> observations = {obs(0, 1, 10), obs(1, 1, 10), obs(2, 1, 2),
                                           obs(3, 2, 10), obs(4, 2, 10), obs(5, 2, 2)};
  observations[1].frame = 0;
  observations[2].frame = 1;
  const ClusterMetrics m = cluster_metrics({cluster(1, {0, 1}), cluster(2, {3, 4})}, observations);
  EXPECT_EQ(m.instances_seen_twice, 1);
  EXPECT_EQ(m.instances_exactly_one_cluster, 1);
  EXPECT_DOUBLE_EQ(m.completeness, (2.0 / 3.0 + 2.0 / 3.0) / 2.0);
}

TEST(ClusterMetrics, PerfectClustering) {
  const std::vector<Observation> observations = {obs(0, 1, 10), obs(1, 1, 10), obs(2, 2, 7)};
  const ClusterMetrics m = cluster_metrics({cluster(1, {0, 1}), cluster(2, {2})}, observations);
  EXPECT_DOUBLE_EQ(m.purity, 1.0);
  EXPECT_DOUBLE_EQ(m.completeness, 1.0);
  EXPECT_EQ(m.instances_recovered, 2);
  EXPECT_EQ(m.instances_seen_twice, 1);
  EXPECT_EQ(m.instances_exactly_one_cluster, 1);
}

TEST(ClusterMetrics, OneClusterButNotDominated) {
  // Instance 1's two observations share a cluster that instance 2 dominates: not "exactly one".
  const std::vector<Observation> observations = {obs(0, 1, 5), obs(1, 1, 5), obs(2, 2, 30)};
  const ClusterMetrics m = cluster_metrics({cluster(1, {0, 1, 2})}, observations);
  EXPECT_DOUBLE_EQ(m.purity, 30.0 / 40.0);
  EXPECT_DOUBLE_EQ(m.completeness, 1.0);
  EXPECT_EQ(m.instances_recovered, 1);
  EXPECT_EQ(m.instances_exactly_one_cluster, 0);
}

TEST(ClusterMetrics, EmptyAndUnknownIds) {
  const ClusterMetrics m = cluster_metrics({}, {});
  EXPECT_DOUBLE_EQ(m.purity, 1.0);
  EXPECT_DOUBLE_EQ(m.completeness, 1.0);
  EXPECT_EQ(m.true_instances, 0);
  EXPECT_THROW(cluster_metrics({cluster(1, {9})}, {obs(0, 1, 3)}), core::Error);
}

}  // namespace
}  // namespace ctxmap::association
