#pragma once
// Generated halls for users' layouts and for tests (docs/scenes.md, "Generated halls"): rack rows,
// staging zones, workshops and yards between driving lanes, stations and goods on the walls,
// L- and U-shaped halls, a route through every aisle that closes loops, and optionally a robot
// drawn from the seed. Same options, same scene, on every platform.

#include <cstdint>
#include <string>
#include <vector>

#include "ctxmap/sim/footprint_geometry.hpp"
#include "ctxmap/sim/hall_content.hpp"
#include "ctxmap/sim/scene.hpp"

namespace ctxmap::sim {

struct SceneGeneratorOptions {
  std::uint64_t seed = 1;
  double size_x = 40.0;  // inner hall size [m]
  double size_y = 30.0;
  std::string style = "mixed";    // warehouse | lab | yard | mixed
  std::string robot = "default";  // default | random | given
  RobotSpec given_robot;          // used when robot == "given"
};

inline constexpr double kMinHallSize = 10.0, kMaxHallSize = 500.0;

struct GeneratedScene {
  Scene scene;
  std::vector<AisleSpec> aisles;  // every rack aisle, driven end to end by the route
  std::vector<Box2> blocked;      // cut-off floor of L- and U-shaped halls
  std::string shape;              // rectangle | L | U
  double route_length = 0.0;      // [m]
};

// Throws core::Error naming the option for a bad style, robot mode or size.
GeneratedScene generate_hall(const SceneGeneratorOptions& options);

}  // namespace ctxmap::sim
