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

// What a join must respect besides the names.
struct MergeLimits {
  // merge_pieces: two objects holding pieces of common masks are one only when they shared a mask
  // in at least this share of the frames in which both were observed. One mask over two objects
  // in a far view (a row of touching pallets, one colour at that distance) does not join what the
  // nearer views show apart; a conveyor's two sides, in one mask whenever both are in view, join.
  // 0: any common mask joins.
  double pieces_share = 0.25;
  // [m] the joined object's footprint fits a rectangle of max_width x max_length (association's
  // object-size limit); either <= 0: no size limit. `resolution` is the footprints' cell size.
  double max_width = 0.0;
  double max_length = 0.0;
  double resolution = 0.05;
};

// Objects (one per cluster, in cluster order) that hold pieces of a common mask, masks_of[i]
// listing the (frame, mask) pairs whose pieces object i holds and frames_of[i] the frames in which
// object i was observed (sorted, unique; where missing, the share is 1), and that are named alike
// become one when the pieces' evidence holds (limits.pieces_share) and the result is object-sized:
// the smallest instance id, views and cell hits added up, footprints united. Different names keep
// the pieces apart: a pallet jack and its load, an object and the wall its mask bled onto. Pairs
// join strongest evidence first (share of frames, then frames in a common mask, then instance ids),
// each join checked against the size of what is joined so far. Ordered by instance.
std::vector<ObjectLabel> merge_pieces(const std::vector<ObjectLabel>& objects,
                                      const std::vector<std::vector<std::pair<int, int>>>& masks_of,
                                      const std::vector<std::vector<int>>& frames_of,
                                      const SameClass& same_class, const MergeLimits& limits);

// Objects named alike whose footprints come within `reach` cells (Chebyshev) of each other are one
// object seen in pieces: the VLM's view of the whole object joins what the 2D footprints could
// not, while the result is object-sized (limits' max_width, max_length). reach < 0: unchanged.
// Joined as merge_pieces joins.
std::vector<ObjectLabel> merge_alike(std::vector<ObjectLabel> objects, int reach,
                                     const SameClass& same_class, const MergeLimits& limits);

}  // namespace ctxmap::fusion
