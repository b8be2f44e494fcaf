#pragma once
// The surface test (projection.hpp) takes every scan surface to be occluder_height tall, because
// the scan alone cannot tell a pallet from a wall. The masks can: where the image shows, at a
// hidden point's pixel, a mask that neither end of the hiding surface lies in, the occluder does
// not reach up there, and the camera looks over it at the point.

#include <vector>

#include "ctxmap/core/geometry.hpp"
#include "ctxmap/perception/mask.hpp"
#include "ctxmap/perception/projection.hpp"

namespace ctxmap::perception {

// The index of the first mask holding the pixel nearest `pixel`, or -1.
int mask_at(const std::vector<Mask>& masks, const core::Vec2& pixel);

// Keeps (kept = true) the points only the surface test dropped whose pixel lies in a mask that
// holds neither projected end of the hiding surface, and whose depth lies within depth_margin of
// the depths of the points that mask sees directly (kept before this call). Points whose occluder
// has an end outside the image or outside every mask stay dropped (an occluder the segmenter missed
// still hides), and so do points on a mask that sees nothing directly or sees it all nearer or
// farther (the mask's object then lies elsewhere along the ray). This trusts every mask to be one
// whole object; a mask covering only an occluder's upper part would let what stands right behind
// the occluder through.
void see_over_occluders(std::vector<ProjectedPoint>& projected, const std::vector<Mask>& masks,
                        double depth_margin);

}  // namespace ctxmap::perception
