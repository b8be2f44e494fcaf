#pragma once
// Groups observations of the same object across keyframes by footprint overlap.

#include <string_view>
#include <vector>

#include "ctxmap/association/observation.hpp"

namespace ctxmap::association {

struct ClusteringConfig {
  double iou_threshold = 0.3;
  double resolution = 0.05;
  int dilation_cells = 1;
  int min_points = 5;
};

template <class V>
void visit_fields(V& v, ClusteringConfig& c) {
  v.field("iou_threshold", c.iou_threshold,
          "two observations join when their footprint IoU is strictly above this");
  v.field("resolution", c.resolution, "footprint cell size [m]");
  v.field("dilation_cells", c.dilation_cells,
          "cells each footprint grows by on every side, to absorb scan noise");
  v.field("min_points", c.min_points, "observations with fewer points join no cluster");
}

// Recomputes every observation's footprint from its points (hence the non-const argument), then
// joins pairs with IoU > iou_threshold transitively. Observations with fewer than min_points points
// end up in no cluster; every other one is in exactly one (possibly alone). Only observations that
// share a cell are compared, so the cost grows with the number of overlapping pairs, not with the
// square of the number of observations.
//
// Result: members sorted by observation id, clusters ordered by their smallest member id and
// numbered 1..n, so the output does not depend on input order. A cluster's gt_instance is the
// instance with the most points among members with known gt_instance (ties: smaller id), or -1.
std::vector<Cluster> cluster_observations(std::vector<Observation>& observations,
                                          const ClusteringConfig& config);

// The ideal clustering: one cluster per ground-truth instance > 0, over observations with at least
// min_points points; same ordering and numbering as cluster_observations. Footprints are taken
// as stored in the observations.
std::vector<Cluster> oracle_clusters(const std::vector<Observation>& observations, int min_points);

}  // namespace ctxmap::association
