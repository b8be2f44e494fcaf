#pragma once
// Map fusion (paper, section IV-E): the geometric map's points take the class, instance and
// movability of the object whose footprint holds them, and each object is summarised by the points
// it got (centroid, convex hull, oriented box).
//
// Which object a point takes:
//  1. the objects whose footprint holds the point's cell (floor(x / res), floor(y / res));
//  2. if none, the objects holding a cell within `tolerance_cells` (Chebyshev) of it, nearest cell
//     first (Euclidean distance from the point to the cell's square), so a point just outside a
//     footprint, e.g. quantised into the next cell, still joins its object;
//  3. ties (several objects at the same distance, e.g. overlapping footprints) go, with
//     CellOwner::kShare, to the object whose observations hit the cell in the larger share of its
//     views (hits / views); then, and with CellOwner::kViews first, to the object seen in more
//     views, then to the smaller instance id so the result does not depend on the input order.
//     The share asks how consistently an object's views put the cell in it, so an object seen in
//     many views cannot take a neighbour's cells on the strength of its view count alone: a cell
//     only hull filling or dilation gave it (share 0) yields to a neighbour whose observations hit
//     the cell, and a few stray hits in forty views (a mask edge bleeding onto the neighbour)
//     lose to a neighbour whose views show the cell every time.
// Objects without cell hits all have share 0 everywhere, so kShare then decides as kViews does.
// Points no object reaches stay unlabeled, instance 0, movability unknown.

#include <cstdint>
#include <string>
#include <vector>

#include "ctxmap/core/geometry.hpp"
#include "ctxmap/core/polygon.hpp"
#include "ctxmap/fusion/semantic_map.hpp"

namespace ctxmap::fusion {

std::vector<SemanticPoint> fuse(const std::vector<core::Vec2>& gm_points,
                                const std::vector<ObjectLabel>& objects, double resolution,
                                int tolerance_cells = 1, CellOwner owner = CellOwner::kShare);

struct ObjectSummary {
  int instance = 0;
  std::string class_name;
  core::Movability movability = core::Movability::kUnknown;
  std::string explanation;
  int views = 0;
  int points = 0;  // semantic points that took this instance
  core::Vec2 centroid = core::Vec2::Zero();
  std::vector<core::Vec2> footprint_polygon;  // convex hull, counter-clockwise, no repeated vertex
  core::OrientedBox box;
};

// One summary per object, in the order of `objects`. Objects that got no point are listed with
// points = 0 and the geometry of their footprint cells' centres (hence `resolution`).
std::vector<ObjectSummary> summarize_objects(const std::vector<SemanticPoint>& points,
                                             const std::vector<ObjectLabel>& objects,
                                             double resolution);

// The colour of a class in every output (PLY, figures): a fixed palette indexed by a hash of the
// name, so a class keeps its colour across runs and maps; unlabeled is grey.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};
Rgb class_color(const std::string& class_name);

}  // namespace ctxmap::fusion
