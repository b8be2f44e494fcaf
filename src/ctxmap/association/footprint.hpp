#pragma once
// Footprints: the map cells an observation covers, and the set operations association needs.

#include <vector>

#include "ctxmap/association/observation.hpp"
#include "ctxmap/core/geometry.hpp"

namespace ctxmap::association {

// Cells (floor(x / resolution), floor(y / resolution)) containing the points, each grown by a
// square of dilation_cells on every side, so two scans of the same surface a few centimetres apart
// still overlap. Non-finite points are skipped. Throws core::Error when resolution <= 0 or
// dilation_cells < 0.
Footprint make_footprint(const std::vector<core::Vec2>& points, double resolution,
                         int dilation_cells);

// `footprint` plus the cells behind each point as seen from `viewpoint`, up to `depth` metres
// further along the ray: a single view shows one face of an object, and the rest of it lies in the
// shade of that face, so two views of different faces of one object overlap there. Returns the
// footprint unchanged when depth <= 0 or the viewpoint is not finite.
Footprint make_region(const Footprint& footprint, const std::vector<core::Vec2>& points,
                      const core::Vec2& viewpoint, double depth, double resolution);

// |a ∩ b| / |a ∪ b|; 0 when both are empty. Linear merge of the sorted keys, no allocation.
double footprint_iou(const Footprint& a, const Footprint& b);

// Sorted, unique union.
Footprint footprint_union(const Footprint& a, const Footprint& b);

// The convex hull of the cells' centres, in cell units (cell (x, y) is the point (x, y)).
std::vector<core::Vec2> cell_hull(const Footprint& cells);

// The cells whose centres lie inside or on the convex hull of the cells' centres, the cells
// themselves included, sorted and unique: where an object seen as a few faces lies. Cells all on
// one line give the cells on the segment between its ends; fewer than two cells come back as
// they are. `hull`, when the caller has it already, is cell_hull(cells).
Footprint hull_cells(const Footprint& cells);
Footprint hull_cells(const Footprint& cells, const std::vector<core::Vec2>& hull);

// Whether the cells fit a rectangle of max_width x max_length metres in some orientation (the
// minimum-area rectangle of their centres, grown by one cell). A limit <= 0 lets nothing fit.
bool fits_rectangle(const Footprint& cells, double resolution, double max_width, double max_length);

}  // namespace ctxmap::association
