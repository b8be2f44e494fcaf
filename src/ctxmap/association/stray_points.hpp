#pragma once
// A mask's points are mostly its object's, plus strays: surfaces seen past the object's edge or
// through it (a wall behind a rack) that the overlap filter could not rule out.

#include <vector>

#include "ctxmap/core/geometry.hpp"

namespace ctxmap::association {

// Splits the points into groups linked by steps of at most `gap` metres and keeps the largest group
// and the groups with at least `keep_fraction` of its points that lie wholly within `max_extent`
// of its centroid (one object's reach; <= 0: no limit); order is preserved. gap <= 0 keeps all.
// Linear in the number of points (a hash grid of gap-sized cells).
std::vector<core::Vec2> drop_stray_points(const std::vector<core::Vec2>& points, double gap,
                                          double keep_fraction, double max_extent);

// The groups drop_stray_points keeps (the largest first among equals always), in point_groups'
// order. gap must be > 0.
std::vector<std::vector<std::size_t>> kept_groups(const std::vector<core::Vec2>& points, double gap,
                                                  double keep_fraction, double max_extent);

// The points split into groups linked by steps of at most `gap` metres: indices into `points`,
// each group in input order, groups ordered by their first point. Non-finite points join no group.
std::vector<std::vector<std::size_t>> point_groups(const std::vector<core::Vec2>& points,
                                                   double gap);

}  // namespace ctxmap::association
