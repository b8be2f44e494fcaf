# A second hall with a different layout: 24 x 12 m, two rows of racks forming a central aisle, a
# staging area with pallets and boxes, an interior wall with a door gap, and stations on pillars.
# The robot drives down the aisle, turns through the staging area and comes back along the south
# wall. Used to check that results do not depend on the demo hall's layout.
name: aisle_hall
seed: 21

hall:
  size_x: 24.0
  size_y: 12.0
  height: 6.0
  wall_color: [190, 196, 205]
  floor_color: [140, 142, 150]
  walls:
    - {from: [17.0, 0.0], to: [17.0, 4.0], thickness: 0.25}
    - {from: [17.0, 6.5], to: [17.0, 12.0], thickness: 0.25}
  markings:
    - {from: [1.0, 6.0], to: [16.0, 6.0], width: 0.08, color: [240, 240, 240]}
    - {from: [18.0, 2.0], to: [23.0, 2.0], width: 0.12}
  lighting: {ambient: 0.55, diffuse: 0.5, direction: [-0.4, 0.3, 1.0]}

objects:
  - {id: 1, name: rack_n1, class: shelf, movability: immovable, prefab: shelf, aliases: [rack, pallet rack], pose: {x: 3.0, y: 8.3}}
  - {id: 2, name: rack_n2, class: shelf, movability: immovable, prefab: shelf, aliases: [rack, pallet rack], pose: {x: 6.0, y: 8.3}}
  - {id: 3, name: rack_n3, class: shelf, movability: immovable, prefab: shelf, aliases: [rack, pallet rack], pose: {x: 9.0, y: 8.3}}
  - {id: 4, name: rack_s1, class: shelf, movability: immovable, prefab: shelf, aliases: [rack, pallet rack], pose: {x: 4.5, y: 3.7}}
  - {id: 5, name: rack_s2, class: shelf, movability: immovable, prefab: shelf, aliases: [rack, pallet rack], pose: {x: 7.5, y: 3.7}}
  - id: 6
    name: charger
    class: charging station
    aliases: [charger]
    movability: immovable
    prefab: charging_station
    pose: {x: 23.7, y: 9.0, yaw: 3.14159265}
    labels: [{text: CHARGING STATION, width: 1.5, height: 0.4}]
  - id: 7
    name: transfer
    class: transfer station
    aliases: [handover station]
    movability: immovable
    prefab: transfer_station
    pose: {x: 13.0, y: 0.8, yaw: 1.5707963}
    labels: [{text: TRANSFER STATION, width: 1.25, height: 0.36}]
  - {id: 8, name: barrier, class: barrier, movability: immovable, prefab: barrier, aliases: [safety barrier, railing], pose: {x: 19.5, y: 4.6}}
  - {id: 9, name: pallet_a, class: pallet, movability: movable, prefab: euro_pallet, aliases: [euro pallet], pose: {x: 19.5, y: 9.1, yaw: 0.3}}
  - {id: 10, name: pallet_b, class: pallet, movability: movable, prefab: euro_pallet, aliases: [euro pallet], pose: {x: 21.8, y: 6.6, yaw: -0.2}}
  - {id: 11, name: box_a, class: box, movability: movable, prefab: box, aliases: [carton], pose: {x: 19.4, y: 10.6}}
  - {id: 12, name: box_b, class: box, movability: movable, prefab: box, scale: [1.3, 1.3, 1.2], aliases: [carton], pose: {x: 12.0, y: 10.8, yaw: 0.7}}
  - {id: 13, name: cage, class: container, movability: movable, prefab: container, aliases: [lattice box, bin], pose: {x: 14.5, y: 9.5, yaw: 0.1}}
  - {id: 14, name: jack, class: pallet jack, movability: mobile, prefab: pallet_jack, aliases: [pallet truck], pose: {x: 21.0, y: 3.3, yaw: 2.8}}
  - {id: 15, name: loaded_pallet, class: pallet, movability: mobile, prefab: euro_pallet, aliases: [pallet on pallet jack], on: jack, pose: {x: 0.0, y: 0.0}}
  - {id: 16, name: amr, class: amr, movability: mobile, prefab: amr, aliases: [mobile robot], pose: {x: 22.6, y: 9.0, yaw: 0.0}}
  - {id: 17, name: worker, class: person, movability: mobile, prefab: person, aliases: [human, worker], pose: {x: 11.0, y: 6.8, yaw: 3.0}}
  - {id: 18, name: trolley, class: tool cabinet, movability: mobile, prefab: tool_cabinet, aliases: [tool trolley], pose: {x: 15.3, y: 2.0, yaw: -0.4}}
  - {id: 19, name: forklift, class: forklift, movability: mobile, prefab: forklift, aliases: [fork lift], pose: {x: 2.5, y: 0.9, yaw: 0.0}}
  - {id: 20, name: conveyor, class: conveyor, movability: immovable, prefab: conveyor, aliases: [roller conveyor], pose: {x: 22.3, y: 0.6}}

robot:
  laser_rate_hz: 10.0
  camera_rate_hz: 2.0

route:
  speed: 0.5
  turn_rate: 0.5
  waypoints:
    - {x: 1.5, y: 6.0}
    - {x: 15.5, y: 6.0}
    - {x: 18.5, y: 5.3}
    - {x: 21.0, y: 5.3, yaw: 1.5707963}
    - {x: 21.0, y: 8.0, yaw: 3.14159265}
    - {x: 18.5, y: 5.0}
    - {x: 15.5, y: 2.3}
    - {x: 1.5, y: 2.3}
    - {x: 1.5, y: 6.0}
