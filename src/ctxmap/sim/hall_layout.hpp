#pragma once
// The floor plan of a generated hall: wall bands (stations, staging zones), a grid of driving
// lanes, blocks between the lanes (rack rows, staging, workshop or yard) with the corridors the
// route drives through, and for L- and U-shaped halls the cut-off part behind interior walls.

#include <string>
#include <vector>

#include "ctxmap/core/rng.hpp"
#include "ctxmap/sim/footprint_geometry.hpp"
#include "ctxmap/sim/scene.hpp"

namespace ctxmap::sim {

enum class BlockKind { kRacks, kStaging, kWorkshop, kYard };
const char* block_kind_name(BlockKind kind);

struct HallBlock {
  int ix = 0, iy = 0;                     // column and row in the block grid
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // floor area between the lanes
  BlockKind kind = BlockKind::kRacks;
  std::vector<double> corridors_y;     // centre lines the route drives along x (rack aisles)
  std::vector<double> corridor_width;  // free width of each corridor [m]
};

struct HallLayout {
  double size_x = 0, size_y = 0;
  double lane_width = 2.4;
  std::vector<double> lane_x;       // centres of the lanes along y (block columns lie between them)
  std::vector<double> lane_y;       // centres of the lanes along x
  std::string shape = "rectangle";  // rectangle | L | U
  std::vector<Box2> blocked;        // cut-off floor behind interior walls: never reachable
  std::vector<WallSpec> walls;      // the interior walls that cut it off
  std::vector<HallBlock> blocks;    // reachable blocks only
  std::vector<Box2> lanes;          // lane rectangles (kept clear for driving)

  bool is_blocked(const Box2& box) const;  // overlaps cut-off floor
};

struct LayoutStyle {
  double block_target_x = 16.0;  // preferred block length along x [m]
  double block_target_y = 11.0;
  std::vector<double> kind_weights{1, 1, 1, 1};  // racks, staging, workshop, yard
  bool every_kind = false;  // each weighted kind at least once (when there are enough blocks)
};

// Draws the plan for a hall of the given size; block kinds follow the style's weights, the
// heaviest always present.
HallLayout make_layout(double size_x, double size_y, const LayoutStyle& style, core::Rng& rng);

}  // namespace ctxmap::sim
