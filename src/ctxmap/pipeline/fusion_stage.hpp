#pragma once
// Stage 5 of the pipeline (paper, section IV-E): the GM points with class, instance and movability
// from the clusters' footprints and the reasoning stage's answers.
//
// Run-directory artifacts: semantic_map.ply, semantic_map.csv, objects.json (docs/fusion.md),
// semantic_map.png and movability_map.png over the occupancy grid.

#include <filesystem>
#include <utility>
#include <vector>

#include "ctxmap/fusion/grow.hpp"
#include "ctxmap/fusion/semantic_map.hpp"
#include "ctxmap/io/recording.hpp"

namespace ctxmap::pipeline {

struct FusionStageConfig {
  int tolerance_cells = 6;
  int merge_alike_cells = -1;
  bool merge_pieces = true;
  bool fill_hull = true;
  fusion::GrowConfig grow;
  double oracle_tolerance_m = 0.10;
};

template <class V>
void visit_fields(V& v, FusionStageConfig& c) {
  v.field("tolerance_cells", c.tolerance_cells,
          "a GM point whose cell no cluster footprint holds takes the nearest footprint within "
          "this many cells (Chebyshev); 0: exact cells only. Points on walls beside an object may "
          "join it; the keyframes saw only part of each object, and every scan hit the rest");
  v.field("merge_alike_cells", c.merge_alike_cells,
          "clusters the reasoning stage named alike whose footprints come within this many cells "
          "are one object (its pieces); -1: never merge");
  v.field("merge_pieces", c.merge_pieces,
          "clusters holding pieces of one mask (perception.split_masks) that the reasoning stage "
          "named alike are one object: the mask showed one thing whose points the laser saw with "
          "a gap (a pallet's stringers, a conveyor's two sides)");
  v.field("fill_hull", c.fill_hull,
          "a cluster covers the convex hull of its footprint, not only the cells its observations "
          "hit (the GM holds what every scan hit; keyframes saw a part)");
  v.field("grow_gap", c.grow.gap,
          "[m] unlabeled points linked by steps up to this long to the points of exactly one named "
          "object join it while it stays object-sized (grow_max_width x grow_max_length): the "
          "faces the keyframes never showed, which the scans hit; 0 disables");
  v.field("grow_max_width", c.grow.max_width, "[m] see grow_gap (as association.max_object_width)");
  v.field("grow_max_length", c.grow.max_length,
          "[m] see grow_gap (as association.max_object_length)");
  v.field(
      "oracle_tolerance_m", c.oracle_tolerance_m,
      "oracle fusion: how far outside a ground-truth footprint a point still belongs to it [m]");
}

// Objects (one per cluster, in cluster order) that hold pieces of a common mask, masks_of[i]
// listing the (frame, mask) pairs whose pieces object i holds, and that are named alike (same
// normalised class, not unknown) become one: the smallest instance id, views added up, footprints
// united. Different names keep the pieces apart: a pallet jack and its load, an object and the
// wall its mask bled onto. Ordered by instance.
std::vector<fusion::ObjectLabel> merge_pieces(
    const std::vector<fusion::ObjectLabel>& objects,
    const std::vector<std::vector<std::pair<int, int>>>& masks_of);

struct FuseStageSummary {
  std::size_t points = 0;
  std::size_t labelled_points = 0;
  int objects = 0;
  double wall_s = 0.0;
};

// Reads gm_points.csv, clusters.json, reasoning.jsonl, observations.json (with merge_pieces) and
// map.yaml from `run`. With `oracle`
// (the recording, for its ground truth; poses.csv is read too), points take the ground-truth
// instance instead (the paper's "fusion GT"), with the attributes predicted for the cluster that
// covers most of that instance's points.
// With `truth_attributes` as well (every module an oracle), each true instance takes its true
// class and movability, also where no cluster covers it.
FuseStageSummary run_fuse_stage(const FusionStageConfig& config, const std::filesystem::path& run,
                                const io::Recording* oracle = nullptr,
                                bool truth_attributes = false);

}  // namespace ctxmap::pipeline
