#pragma once
// The smallest scene the CLI tests record: a 6 x 5 m hall, one pallet, a 1 m route, a tiny camera
// (under a second to simulate).

namespace ctxmap::testing {

inline constexpr const char* kSmallSceneYaml = R"(name: small
hall: {size_x: 6, size_y: 5, height: 3}
objects:
  - {id: 1, class: pallet, movability: movable, prefab: euro_pallet, pose: {x: 4, y: 2.5}}
robot: {camera: {width: 96, height: 72}}
route: {waypoints: [{x: 1, y: 2.5}, {x: 2, y: 2.5}]}
)";

}  // namespace ctxmap::testing
