#pragma once
// The keyframes show each object from a few sides; the geometric map holds every face any scan
// hit. Points on an object's unseen faces are linked to its labelled points along the surface,
// while walls run on far past any object.

#include <vector>

#include "ctxmap/fusion/semantic_map.hpp"

namespace ctxmap::fusion {

struct GrowConfig {
  double gap = 0.15;  // [m] steps along one surface
  // [m] the largest object. Not a knob of its own: the pipeline passes association's
  // max_object_width and max_object_length, the one object-size limit. 0 lets nothing grow.
  double max_width = 0.0;
  double max_length = 0.0;
};

// Each group of unlabeled points (linked by steps up to config.gap) that touches, within gap, the
// points of exactly one object named by a class (not unknown) joins that object when the object's
// points with the group's fit a max_width x max_length rectangle. Groups touching no object or
// several, and groups that would make their object too big (a wall the object stands against),
// stay unlabeled. Returns how many points joined an object.
std::size_t grow_into_unlabeled(std::vector<SemanticPoint>& points, const GrowConfig& config);

}  // namespace ctxmap::fusion
