#pragma once
// How the predicted instances relate to the true ones beyond PQ's one-to-one matching: how many
// true instances are merged with another one, and how many are split into several predicted ones.
//
// Definitions (docs/map-completeness.md, "Instances merged and split"). Only map points whose truth
// is valid (not void) count. For a true instance g with N_g such points and a predicted segment s
// (instance > 0) holding n(g, s) of them, s is a significant part of g when
// n(g, s) >= min_share * N_g (and n(g, s) > 0).
// - g is split when two or more predicted segments are significant parts of it.
// - g is merged when a predicted segment that is a significant part of g is also a significant part
//   of another true instance.
// The same threshold on both sides makes the two errors comparable; a segment holding 20 % of each
// of two objects is what a person reading the map calls one blob for two objects, and with
// min_share <= 0.5 it also means PQ can match at most one of them. Points predicted as instance 0
// (no object) count in N_g but in no segment, so a half-missing object is neither split nor merged.

#include <vector>

#include "ctxmap/eval/gt_on_map.hpp"
#include "ctxmap/fusion/semantic_map.hpp"

namespace ctxmap::eval {

struct InstanceCounts {
  int gt = 0;         // true instances with at least one valid map point
  int predicted = 0;  // distinct predicted instances > 0 over all map points
  int merged = 0;
  int split = 0;
  std::vector<int> merged_ids, split_ids;  // GtObject::id of those counted, ascending
};

// predicted[i] and truth[i] describe the same map point (core::Error when the lengths differ).
InstanceCounts count_instances(const std::vector<fusion::SemanticPoint>& predicted,
                               const std::vector<GtPointLabel>& truth, double min_share = 0.2);

}  // namespace ctxmap::eval
