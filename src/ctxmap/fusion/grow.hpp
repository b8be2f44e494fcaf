#pragma once
// The keyframes show each object from a few sides; the geometric map holds every face any scan
// hit. Points on an object's unseen faces are linked to its labelled points along the surface,
// while walls run on far past any object.

#include <vector>

#include "ctxmap/fusion/semantic_map.hpp"

namespace ctxmap::fusion {

struct GrowConfig {
  double gap = 0.15;        // [m] steps along one surface
  double max_width = 1.5;   // [m] the largest object, as association's free-space merging
  double max_length = 4.0;  // [m]
};

// Each group of unlabeled points (linked by steps up to config.gap) that touches, within gap, the
// points of exactly one object named by a class (not unknown) joins that object when the object's
// points with the group's fit a max_width x max_length rectangle. Groups touching no object or
// several, and groups that would make their object too big (a wall the object stands against),
// stay unlabeled. Returns how many points joined an object.
std::size_t grow_into_unlabeled(std::vector<SemanticPoint>& points, const GrowConfig& config);

}  // namespace ctxmap::fusion
