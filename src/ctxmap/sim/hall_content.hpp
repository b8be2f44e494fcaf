#pragma once
// What stands in a generated hall: wall bands with stations, staging zones, cabinets, conveyors and
// barriers; blocks of rack rows, staging areas, workshops and yards, each with the corridors the
// route drives along. Everything goes through the Placer, so nothing intersects.

#include <vector>

#include "ctxmap/core/rng.hpp"
#include "ctxmap/sim/hall_layout.hpp"
#include "ctxmap/sim/scene_placer.hpp"

namespace ctxmap::sim {

// Relative weights of the groups set along a wall or a block's strip, in this order: staging
// goods, charging station (with a docked AMR), transfer station (with a worker), conveyor line,
// tool cabinets, barrier run, parked carrier with its load, a person or AMR, empty floor.
struct GroupMix {
  std::vector<double> weights{1, 0.4, 0.4, 0.3, 0.3, 0.4, 0.2, 0.2, 0.5};
};

// Half width of the band kept clear around each corridor centre line: the robot's half width
// plus the clearance margin.
struct ContentParams {
  double corridor_clear = 0.4;
  double aisle_min = 1.4, aisle_max = 4.0;  // rack aisle widths [m]
};

// A rack aisle: centre line from (x0, y) to (x1, y) and its free width between the rack faces.
struct AisleSpec {
  double x0 = 0, x1 = 0, y = 0, width = 0;
};

void fill_wall_bands(Placer& placer, const HallLayout& layout, const GroupMix& mix, core::Rng& rng);
// Decides the block's corridors (and for racks its aisles, appended to `aisles`), then fills it.
void fill_block(Placer& placer, HallBlock& block, const ContentParams& params,
                std::vector<AisleSpec>& aisles, core::Rng& rng);

}  // namespace ctxmap::sim
