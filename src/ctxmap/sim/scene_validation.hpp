#pragma once
// Checks a generated scene against what the generator promises: no two objects intersect (their
// footprints, oriented boxes from the prefab sizes times scale, overlap by at most the touching
// tolerance), everything stands inside the reachable hall, the robot's base keeps a margin to every
// object and wall along the whole route (turning in place included), and the route drives every
// rack aisle end to end.

#include <string>
#include <vector>

#include "ctxmap/sim/footprint_geometry.hpp"
#include "ctxmap/sim/hall_content.hpp"
#include "ctxmap/sim/scene.hpp"

namespace ctxmap::sim {

struct ValidationLimits {
  double touch_tolerance = 0.003;  // [m] overlap still counted as touching
  double route_margin = 0.05;      // [m] clearance of the robot base along the route
};

// Problems found, one line each; empty when the scene holds its promises.
std::vector<std::string> validate_generated_scene(const Scene& scene,
                                                  const std::vector<AisleSpec>& aisles,
                                                  const std::vector<Box2>& blocked,
                                                  const ValidationLimits& limits = {});

}  // namespace ctxmap::sim
