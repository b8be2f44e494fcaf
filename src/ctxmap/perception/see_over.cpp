#include "ctxmap/perception/see_over.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ctxmap::perception {

int mask_at(const std::vector<Mask>& masks, const core::Vec2& pixel) {
  for (std::size_t m = 0; m < masks.size(); ++m)
    if (mask_holds(masks[m], pixel)) return static_cast<int>(m);
  return -1;
}

namespace {

// The first mask other than `skip` met going down the image from `pixel` in its column (pixels in
// no mask are passed over), or -1 when the column ends first.
int mask_below(const std::vector<Mask>& masks, const core::Vec2& pixel, int skip) {
  if (masks.empty()) return -1;
  const int rows = masks.front().bitmap.rows;
  for (int y = static_cast<int>(std::lround(pixel.y())); y < rows; ++y) {
    const int m = mask_at(masks, core::Vec2(pixel.x(), y));
    if (m >= 0 && m != skip) return m;
  }
  return -1;
}

}  // namespace

void see_over_occluders(std::vector<ProjectedPoint>& projected, const std::vector<Mask>& masks,
                        double depth_margin, bool bare_masks) {
  // Each mask's depth range over the points the camera sees directly: a point seen over an
  // occluder must lie within it, or the mask's object is elsewhere along the ray (the rack behind
  // a pallet jack, the wall behind a forklift's roof).
  std::vector<double> nearest(masks.size(), std::numeric_limits<double>::infinity());
  std::vector<double> farthest(masks.size(), -std::numeric_limits<double>::infinity());
  for (const ProjectedPoint& p : projected) {
    if (!p.kept) continue;
    for (std::size_t m = 0; m < masks.size(); ++m)
      if (mask_holds(masks[m], p.pixel)) {
        nearest[m] = std::min(nearest[m], p.depth);
        farthest[m] = std::max(farthest[m], p.depth);
      }
  }
  std::vector<std::size_t> reprieved;
  for (std::size_t i = 0; i < projected.size(); ++i) {
    const ProjectedPoint& p = projected[i];
    if (!p.behind_surface || p.behind_neighbour || p.kept) continue;
    const int a = p.occluder[0], b = p.occluder[1];
    if (a < 0 || b < 0) continue;
    const core::Vec2& pa = projected[static_cast<std::size_t>(a)].pixel;
    const core::Vec2& pb = projected[static_cast<std::size_t>(b)].pixel;
    const int ma = mask_at(masks, pa), mb = mask_at(masks, pb);
    if (ma < 0 || mb < 0) continue;
    for (std::size_t m = 0; m < masks.size(); ++m) {
      if (!mask_holds(masks[m], p.pixel) || mask_holds(masks[m], pa) || mask_holds(masks[m], pb))
        continue;
      const bool seen_directly = nearest[m] <= farthest[m];
      bool visible = false;
      if (seen_directly) {
        visible = p.depth >= nearest[m] - depth_margin && p.depth <= farthest[m] + depth_margin;
      } else if (bare_masks) {
        // Nothing of this mask reaches the camera directly, so no depth says where its object
        // stands. The image still does: right below the point, in its column, the occluder's own
        // mask begins. The mask then rises behind the occluder's visible top, and the camera,
        // looking over that top, sees the mask where the point projects.
        const int below = mask_below(masks, p.pixel, static_cast<int>(m));
        visible = below >= 0 && (below == ma || below == mb);
      }
      if (visible) {
        reprieved.push_back(i);
        break;
      }
    }
  }
  for (std::size_t i : reprieved) projected[i].kept = true;
}

}  // namespace ctxmap::perception
