#pragma once
// A mask shows one object. A laser point whose pixel lies in a mask is on that object only if the
// object does not stand in front of it. The camera looks down at the floor, so an object's mask
// ends, in each image column, where the object meets the floor (or, for one on a carrier, just
// above). When a mask reaches lower in the point's column than the floor some distance in front of
// the point, the mask's object stands nearer to the camera there and the point lies behind it: a
// wall seen past the edge of a mask, or the back of a pallet jack under the pallet it carries. The
// surface test (projection.hpp) cannot know this for objects the laser sees through or over.

#include <array>
#include <optional>
#include <vector>

#include "ctxmap/core/calibration.hpp"
#include "ctxmap/core/geometry.hpp"
#include "ctxmap/perception/mask.hpp"

namespace ctxmap::perception {

// For each image column, the lowest row (largest v) the mask holds, or -1 where it holds none.
std::vector<int> lowest_rows(const Mask& mask);

struct MaskReachTest {
  double margin = 0.5;   // [m] how far in front of the point the object may reach
  int tolerance_px = 1;  // rows of mask-boundary noise ignored
};

// Whether the object of the mask whose lowest_rows are given stands more than test.margin in
// front of p_base (a point in base_link; only x and y are used): the mask holds, in the column
// where the floor point (base_link z = 0, as the surface test takes it) that much nearer to the
// camera shows, a pixel more than tolerance_px rows
// below it. False when that floor point is not in front of the camera or not in the image (no
// evidence either way) or when p_base is within margin of the camera horizontally.
bool object_stands_in_front(const std::vector<int>& mask_lowest_rows, const core::Vec3& p_base,
                            const core::Calibration& calibration, const MaskReachTest& test);

// The two halves of object_stands_in_front, for a point tested against several masks: the pixel
// (u, v) where the floor `margin` in front of p_base shows, which depends on the point alone, or
// nothing when it is not in the image (or p_base is within margin of the camera); and whether a
// mask holds a pixel more than tolerance_px rows below it in that column.
std::optional<std::array<int, 2>> floor_pixel_in_front(const core::Vec3& p_base,
                                                       const core::Calibration& calibration,
                                                       double margin);
bool mask_reaches_below(const std::vector<int>& mask_lowest_rows,
                        const std::optional<std::array<int, 2>>& floor_pixel, int tolerance_px);

}  // namespace ctxmap::perception
