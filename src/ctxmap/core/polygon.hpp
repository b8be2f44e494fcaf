#pragma once
// Convex hulls and minimum-area rectangles of 2D point sets: object footprints in the simulator's
// ground truth, in clustering's size test and in the fused map's object summaries.

#include <vector>

#include "ctxmap/core/geometry.hpp"

namespace ctxmap::core {

// Convex hull (Andrew's monotone chain), counter-clockwise from the lowest-x point, collinear
// points dropped (up to rounding relative to the edge lengths, so points on an edge of a rotated
// grid do not become vertices); fewer than 3 distinct points come back as they are
// (deduplicated, sorted), and so do collinear sets' two ends.
std::vector<Vec2> convex_hull(std::vector<Vec2> points);

// A minimum-area rectangle: size.x() runs along yaw, size.y() across it; yaw in [0, pi/2).
struct OrientedBox {
  Vec2 center = Vec2::Zero();
  Vec2 size = Vec2::Zero();
  double yaw = 0.0;
};
// Minimum-area rectangle of a point set by rotating calipers over its hull's edges; among equal
// areas the first hull edge wins.
OrientedBox min_area_box(const std::vector<Vec2>& points);

// True when p lies inside or on the counter-clockwise convex polygon `ccw` (at least 3 vertices),
// `tolerance` being how far (as a cross product) outside an edge still counts.
bool in_convex_polygon(const std::vector<Vec2>& ccw, const Vec2& p, double tolerance = 0.0);

}  // namespace ctxmap::core
