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
// holds neither projected end of the hiding surface, and
// - whose depth lies within depth_margin of the depths of the points that mask sees directly
//   (kept before this call), or,
// - when the mask sees no point directly and `bare_masks` is set (the laser hits only the
//   occluder: a charging station behind a pallet jack), whose column meets, going down the image
//   from the point's pixel, the mask of one of the occluder's ends before any other mask: the
//   mask rises right behind the occluder's visible top, and the camera looks over that top at it.
// Points whose occluder has an end outside the image or outside every mask stay dropped (an
// occluder the segmenter missed still hides), and so do points on a mask whose directly seen
// points all lie nearer or farther (the mask's object then lies elsewhere along the ray), or on a
// mask that sees nothing directly and stands on something other than the occluder. This trusts
// every mask to be one whole object; a mask covering only an occluder's upper part would let what
// stands right behind the occluder through.
void see_over_occluders(std::vector<ProjectedPoint>& projected, const std::vector<Mask>& masks,
                        double depth_margin, bool bare_masks = false);

}  // namespace ctxmap::perception
