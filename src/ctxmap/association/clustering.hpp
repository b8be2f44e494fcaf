#pragma once
// Groups observations of the same object across keyframes by footprint overlap.

#include <string_view>
#include <vector>

#include "ctxmap/association/free_space.hpp"
#include "ctxmap/association/observation.hpp"
#include "ctxmap/core/config_fields.hpp"

namespace ctxmap::association {

struct ClusteringConfig {
  double iou_threshold = 0.3;
  double resolution = 0.05;
  int dilation_cells = 1;
  int min_points = 5;
  double occluded_depth = 0.5;
  double merge_overlap = 0.5;
  double stray_gap = 0.3;
  double stray_keep = 0.3;
  double max_object_width = 1.5;
  double max_object_length = 4.0;
  double max_free_fraction = 0.05;
};

template <class V>
void visit_fields(V& v, ClusteringConfig& c) {
  v.field("iou_threshold", c.iou_threshold,
          "two observations join when their footprint IoU is strictly above this",
          core::Bounds{0.0, 1.0, true, false});
  v.field("resolution", c.resolution, "footprint cell size [m]", core::above(0.0));
  v.field("dilation_cells", c.dilation_cells,
          "cells each footprint grows by on every side, to absorb scan noise", core::at_least(0));
  v.field("min_points", c.min_points, "observations with fewer points join no cluster",
          core::at_least(0));
  v.field("occluded_depth", c.occluded_depth,
          "[m] an observation's region reaches this far behind its points as seen from the camera "
          "(the unseen rest of the object); 0: regions are the footprints",
          core::at_least(0.0));
  v.field("merge_overlap", c.merge_overlap,
          "after the pairwise grouping, two clusters merge when the cells their regions share are "
          "more than this fraction of the smaller region (views of different faces of one object, "
          "each too small against the whole for the pairwise IoU); >= 1 disables",
          core::at_least(0.0));
  v.field("stray_gap", c.stray_gap,
          "[m] an observation's points split into groups linked by steps up to this long; groups "
          "much smaller than the largest (stray_keep) or reaching farther than max_object_length "
          "from it are strays seen past or through the object and are dropped; 0 keeps every "
          "point",
          core::at_least(0.0));
  v.field("stray_keep", c.stray_keep,
          "groups with at least this fraction of the largest group's points are kept",
          core::in_range(0.0, 1.0));
  v.field("max_object_width", c.max_object_width,
          "[m] free-space merging (needs the run's occupancy grid): two clusters merge when their "
          "union fits a rectangle of max_object_width x max_object_length and the floor between "
          "them was never seen free (a rack's front beam and side brace, each seen from its own "
          "side); 0 disables; fusion's growing keeps to the same size (fusion.grow_gap)",
          core::at_least(0.0));
  v.field("max_object_length", c.max_object_length, "[m] see max_object_width",
          core::at_least(0.0));
  v.field("max_free_fraction", c.max_free_fraction,
          "free-space merging: the share of the cells inside the union's convex hull (outside both "
          "footprints) the occupancy grid may call free",
          core::in_range(0.0, 1.0));
}

// Recomputes every observation's footprint and region from its points (hence the non-const
// argument), then:
// 1. the paper's grouping: pairs whose regions have IoU > iou_threshold join, transitively;
// 2. cluster merging: smallest first, a cluster joins the cluster its accumulated region overlaps
//    most, measured as shared cells over the smaller region, when that exceeds merge_overlap;
//    repeated until nothing merges. One view of an object is a thin line of cells; views of other
//    faces share few cells with it pairwise, but the accumulated object holds them.
// Observations with fewer than min_points points end up in no cluster; every other one is in
// exactly one (possibly alone). Candidates come from a cell index in both steps, so the cost grows
// with the number of overlapping pairs, not with the square of the number of observations.
//
// Result: members sorted by observation id, clusters ordered by their smallest member id and
// numbered 1..n, so the output does not depend on input order. A cluster's gt_instance is the
// instance with the most points among members with known gt_instance (ties: smaller id), or -1.
// 3. free-space merging, when `free_space` is given (see max_object_width).
// Before all that, stray points are dropped from each observation (stray_gap).
std::vector<Cluster> cluster_observations(std::vector<Observation>& observations,
                                          const ClusteringConfig& config,
                                          const FreeSpaceGrid* free_space = nullptr);

// The ideal clustering: one cluster per ground-truth instance > 0, over observations with at least
// min_points points; same ordering and numbering as cluster_observations. Footprints are taken
// as stored in the observations.
std::vector<Cluster> oracle_clusters(const std::vector<Observation>& observations, int min_points);
// The oracle as the cluster stage runs it: footprints like any other clustering's, from points
// cleaned of strays the same way (stray_gap, stray_keep, max_object_length, resolution,
// dilation_cells), so the row measures the grouping alone; then oracle_clusters(min_points).
std::vector<Cluster> oracle_clusters(std::vector<Observation>& observations,
                                     const ClusteringConfig& config);

}  // namespace ctxmap::association
