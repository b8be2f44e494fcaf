#pragma once
// Stage 5 of the pipeline (paper, section IV-E): the GM points with class, instance and movability
// from the clusters' footprints and the reasoning stage's answers.
//
// Run-directory artifacts: semantic_map.ply, semantic_map.csv, objects.json (docs/fusion.md),
// semantic_map.png and movability_map.png over the occupancy grid.

#include <filesystem>
#include <string>
#include <vector>

#include "ctxmap/association/clustering.hpp"
#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/fusion/grow.hpp"
#include "ctxmap/fusion/semantic_map.hpp"
#include "ctxmap/io/recording.hpp"

namespace ctxmap::pipeline {

struct FusionStageConfig {
  int tolerance_cells = 6;
  int merge_alike_cells = -1;
  bool merge_pieces = true;
  double merge_pieces_share = 0.25;
  bool fill_hull = true;
  std::string cell_owner = "share";
  // Only grow.gap is a key here: the size limit is association's (run_fuse_stage passes it on).
  fusion::GrowConfig grow;
};

template <class V>
void visit_fields(V& v, FusionStageConfig& c) {
  v.field("tolerance_cells", c.tolerance_cells,
          "a GM point whose cell no cluster footprint holds takes the nearest footprint within "
          "this many cells (Chebyshev); 0: exact cells only. Points on walls beside an object may "
          "join it; the keyframes saw only part of each object, and every scan hit the rest",
          core::at_least(0));
  v.field("merge_alike_cells", c.merge_alike_cells,
          "clusters the reasoning stage named alike whose footprints come within this many cells "
          "are one object (its pieces); -1: never merge",
          core::at_least(-1));
  v.field("merge_pieces", c.merge_pieces,
          "clusters holding pieces of one mask (perception.split_masks) that the reasoning stage "
          "named alike are one object: the mask showed one thing whose points the laser saw with "
          "a gap (a pallet's stringers, a conveyor's two sides)");
  v.field("merge_pieces_share", c.merge_pieces_share,
          "merge_pieces: two clusters join only when they held pieces of one mask in at least "
          "this share of the frames in which both were observed, and the joined object fits "
          "association.max_object_width x max_object_length; a far view's one mask over a row of "
          "touching pallets does not join what the nearer views show apart; 0: any common mask",
          core::in_range(0.0, 1.0));
  v.field("fill_hull", c.fill_hull,
          "a cluster covers the convex hull of its footprint, not only the cells its observations "
          "hit (the GM holds what every scan hit; keyframes saw a part)");
  v.choice("cell_owner", c.cell_owner, {"views", "share"},
           "which object takes a cell several footprints hold: views (the object seen in more "
           "views) or share (the object whose observations hit the cell in the larger share of its "
           "views, then views); with share an object's many views do not let it take what a "
           "neighbour's views show every time, nor what its own hull filling only guessed");
  v.field("grow_gap", c.grow.gap,
          "[m] unlabeled points linked by steps up to this long to the points of exactly one named "
          "object join it while it stays object-sized (association.max_object_width x "
          "max_object_length): the faces the keyframes never showed, which the scans hit; 0 "
          "disables",
          core::at_least(0.0));
}

struct FuseStageSummary {
  std::size_t points = 0;
  std::size_t labelled_points = 0;
  int objects = 0;
  double wall_s = 0.0;
};

// Reads gm_points.csv, clusters.json, reasoning.jsonl, observations.json (with merge_pieces) and
// map.yaml from `run`. `clustering` gives the object-size limit (max_object_width x
// max_object_length) that growing keeps to. With `oracle` (the recording, for its ground truth;
// poses.csv is read too), points take the ground-truth instance instead (the paper's "fusion
// GT"), with the attributes predicted for the cluster that covers most of that instance's points;
// truth_tolerance_m (eval.tolerance_m) is how far outside a ground-truth footprint a point still
// belongs to it. With `truth_attributes` as well (every module an oracle), each true instance
// takes its true class and movability, also where no cluster covers it. Throws core::Error naming
// the key of an invalid config.
FuseStageSummary run_fuse_stage(const FusionStageConfig& config,
                                const association::ClusteringConfig& clustering,
                                double truth_tolerance_m, const std::filesystem::path& run,
                                const io::Recording* oracle = nullptr,
                                bool truth_attributes = false);

}  // namespace ctxmap::pipeline
