# A scene built for strong parallax between laser and camera: the camera sits 0.9 m to the side of
# the only laser and 0.5 m above it, and narrow objects stand well in front of a wall. Much of the
# wall the laser sees behind each object is hidden from the camera by that object, so without the
# overlap filter those wall points would project onto the object. Used by the perception tests.
name: parallax_test
seed: 5

hall:
  size_x: 12.0
  size_y: 8.0
  height: 3.0

objects:
  - {id: 1, class: barrier, movability: immovable, prefab: barrier, pose: {x: 6.0, y: 3.0, yaw: 1.5707963}}
  - {id: 2, class: box, movability: movable, prefab: box, pose: {x: 5.0, y: 5.2}}
  - {id: 3, class: person, movability: mobile, prefab: person, pose: {x: 4.5, y: 4.0, yaw: 3.14159265}}
  - id: 4
    class: pillar
    movability: immovable
    pose: {x: 5.5, y: 2.0}
    parts: [{shape: cylinder, size: [0.3, 0.3, 2.5], pose: {z: 1.25}, color: [200, 60, 60]}]
  - id: 5
    class: pillar
    movability: immovable
    pose: {x: 4.2, y: 5.8}
    parts: [{shape: cylinder, size: [0.25, 0.25, 2.5], pose: {z: 1.25}, color: [60, 160, 60]}]

robot:
  laser_rate_hz: 5.0
  camera_rate_hz: 5.0
  lasers:
    - {name: front, pose: {x: 0.3, y: -0.45, z: 0.3}, fov_deg: 270, resolution_deg: 0.25, range_max: 20}
  camera:
    pose: {x: 0.3, y: 0.45, z: 0.8}
    hfov_deg: 90

route:
  speed: 0.3
  turn_rate: 0.4
  start_yaw: 0.0
  waypoints:
    - {x: 1.5, y: 4.0}
    - {x: 2.5, y: 4.0, yaw: 0.4}
    - {x: 2.5, y: 3.5, yaw: -0.4}
