#pragma once
// Objects the reasoning stage named alike that the 2D footprints kept apart: the pieces of one mask
// (perception.split_masks) and clusters whose footprints nearly touch (a rack's two faces, a
// conveyor's two sides).

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "ctxmap/fusion/fusion.hpp"

namespace ctxmap::fusion {

// Whether two answered class names name one class (eval::normalize_class decides in the pipeline;
// fusion does not depend on eval). Objects named unknown are never alike.
using SameClass = std::function<bool(const std::string&, const std::string&)>;

// Objects (one per cluster, in cluster order) that hold pieces of a common mask, masks_of[i]
// listing the (frame, mask) pairs whose pieces object i holds, and that are named alike become
// one: the smallest instance id, views and cell hits added up, footprints united. Different names
// keep the pieces apart: a pallet jack and its load, an object and the wall its mask bled onto.
// Ordered by instance.
std::vector<ObjectLabel> merge_pieces(const std::vector<ObjectLabel>& objects,
                                      const std::vector<std::vector<std::pair<int, int>>>& masks_of,
                                      const SameClass& same_class);

// Objects named alike whose footprints come within `reach` cells (Chebyshev) of each other are one
// object seen in pieces: the VLM's view of the whole object joins what the 2D footprints could
// not. reach < 0: unchanged. Joined as merge_pieces joins.
std::vector<ObjectLabel> merge_alike(std::vector<ObjectLabel> objects, int reach,
                                     const SameClass& same_class);

}  // namespace ctxmap::fusion
