#pragma once
// How well a clustering matches ground truth, judged per observation by its gt_instance (the
// majority instance of its points: an observation's points all count as that instance).

#include <vector>

#include "ctxmap/association/observation.hpp"

namespace ctxmap::association {

struct ClusterMetrics {
  // Over all clusters, the share of clustered points that belong to their cluster's majority
  // instance (the instance with the most points in it; ties: smaller id). Structure (0) counts as
  // an instance of its own; observations with unknown instance (-1) are left out of both counts. 1
  // when there are no labelled points.
  double purity = 1.0;
  // For each true instance (gt_instance > 0 among all the observations given), the largest share
  // of its observations that lands in one cluster, averaged over instances. Observations in no
  // cluster (e.g. too few points) count against it. 1 when there are no true instances.
  double completeness = 1.0;
  int clusters = 0;        // number of clusters
  int true_instances = 0;  // distinct gt_instance > 0 among the observations
  // True instances that are the majority instance of at least one cluster.
  int instances_recovered = 0;
  // True instances seen twice whose clustered observations all lie in one single cluster whose
  // majority instance they are: the ideal outcome for an object seen more than once.
  // Observations too small to cluster (min_points) are not held against it; completeness counts
  // them.
  int instances_exactly_one_cluster = 0;
  // True instances with clustered observations in >= 2 frames: the denominator of the one above.
  int instances_seen_twice = 0;
};

// clusters[*].observations hold observation ids (Observation::id), as cluster_observations gives.
// Throws core::Error when a cluster names an id that is not among the observations.
ClusterMetrics cluster_metrics(const std::vector<Cluster>& clusters,
                               const std::vector<Observation>& observations);

}  // namespace ctxmap::association
