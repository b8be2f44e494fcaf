# The demo hall: a 20 x 15 m intralogistics lab like the paper's, 21 object instances of 13 classes
# covering all three movability classes, with the contextual cases (a pallet on the floor is
# movable, a pallet on a pallet jack or forklift is mobile) and stations identified by their text.
# Format: docs/scenes.md. Record it with: ctxmap simulate --scene scenes/demo_hall.yaml --out DIR
name: demo_hall
seed: 7

hall:
  size_x: 20.0
  size_y: 15.0
  height: 5.0
  markings:  # painted lanes either side of the driving loop
    - {from: [2.5, 3.5], to: [16.5, 3.5]}
    - {from: [16.5, 3.5], to: [16.5, 12.1]}
    - {from: [16.5, 12.1], to: [2.5, 12.1]}
    - {from: [2.5, 12.1], to: [2.5, 3.5]}
    - {from: [4.3, 5.3], to: [14.7, 5.3]}
    - {from: [14.7, 5.3], to: [14.7, 10.3]}
    - {from: [14.7, 10.3], to: [4.3, 10.3]}
    - {from: [4.3, 10.3], to: [4.3, 5.3]}

objects:
  # Fixed infrastructure
  - {id: 1, name: rack_west, class: shelf, movability: immovable, prefab: shelf, aliases: [rack, pallet rack, shelving], pose: {x: 4.0, y: 14.3}}
  - {id: 2, name: rack_east, class: shelf, movability: immovable, prefab: shelf, aliases: [rack, pallet rack, shelving], pose: {x: 7.0, y: 14.3}}
  - id: 3
    name: charger
    class: charging station
    aliases: [charger, charging dock]
    movability: immovable
    prefab: charging_station
    pose: {x: 0.25, y: 9.5, yaw: 0.0}
    labels: [{text: CHARGING STATION, width: 1.5, height: 0.4}]
  - id: 4
    name: transfer
    class: transfer station
    aliases: [handover station, loading station]
    movability: immovable
    prefab: transfer_station
    pose: {x: 19.2, y: 7.8, yaw: 3.14159265}
    labels: [{text: TRANSFER STATION, width: 1.25, height: 0.36}]
  - {id: 5, name: conveyor, class: conveyor, movability: immovable, prefab: conveyor, aliases: [conveyor belt, roller conveyor], pose: {x: 10.5, y: 1.0}}
  - {id: 6, name: barrier_west, class: barrier, movability: immovable, prefab: barrier, aliases: [safety barrier, guard rail, railing], pose: {x: 1.6, y: 6.4}}
  - {id: 7, name: barrier_south, class: barrier, movability: immovable, prefab: barrier, aliases: [safety barrier, guard rail, railing], pose: {x: 6.6, y: 2.2, yaw: 1.5707963}}
  # Transportable goods
  - {id: 8, name: pallet_floor_a, class: pallet, movability: movable, prefab: euro_pallet, aliases: [euro pallet, wooden pallet], pose: {x: 13.4, y: 2.7, yaw: 0.2}}
  - {id: 9, name: pallet_floor_b, class: pallet, movability: movable, prefab: euro_pallet, aliases: [euro pallet, wooden pallet], pose: {x: 17.0, y: 5.4, yaw: 1.5707963}}
  - {id: 10, name: box_a, class: box, movability: movable, prefab: box, aliases: [cardboard box, carton, package], pose: {x: 8.6, y: 2.9, yaw: 0.1}}
  - {id: 11, name: box_b, class: box, movability: movable, prefab: box, scale: [1.2, 1.2, 1.0], aliases: [cardboard box, carton, package], pose: {x: 9.5, y: 2.7, yaw: -0.25}}
  - {id: 12, name: box_c, class: box, movability: movable, prefab: box, aliases: [cardboard box, carton, package], pose: {x: 2.3, y: 12.6, yaw: 0.5}}
  - {id: 13, name: gitterbox, class: container, movability: movable, prefab: container, aliases: [lattice box, mesh container, cage, bin], pose: {x: 2.0, y: 2.4, yaw: 0.0}}
  # Things that move by themselves or sit on a carrier
  - {id: 14, name: jack, class: pallet jack, movability: mobile, prefab: pallet_jack, aliases: [hand pallet truck, pallet truck], pose: {x: 10.8, y: 12.6, yaw: -0.5}}
  - {id: 15, name: pallet_on_jack, class: pallet, movability: mobile, prefab: euro_pallet, aliases: [pallet on pallet jack, euro pallet, loaded pallet], on: jack, pose: {x: 0.0, y: 0.0}}
  - {id: 16, name: forklift, class: forklift, movability: mobile, prefab: forklift, aliases: [fork lift, forklift truck], pose: {x: 17.6, y: 12.4, yaw: 3.14159265}}
  - {id: 17, name: pallet_on_forklift, class: pallet, movability: mobile, prefab: euro_pallet, aliases: [pallet on forklift, euro pallet], on: forklift, pose: {x: 0.1, y: 0.0}}
  - {id: 18, name: cabinet, class: tool cabinet, movability: mobile, prefab: tool_cabinet, aliases: [tool trolley, tool cart, rolling cabinet], pose: {x: 17.9, y: 2.2, yaw: 2.5}}
  - {id: 19, name: amr, class: amr, movability: mobile, prefab: amr, aliases: [mobile robot, autonomous mobile robot, agv], pose: {x: 6.2, y: 8.6, yaw: 1.0}}
  - {id: 20, name: worker, class: person, movability: mobile, prefab: person, aliases: [human, worker, operator], pose: {x: 11.8, y: 8.2, yaw: -2.2}}
  - {id: 21, name: box_d, class: box, movability: movable, prefab: box, scale: [0.8, 0.8, 0.9], aliases: [cardboard box, carton, package], pose: {x: 14.3, y: 13.3, yaw: 0.3}}

robot:
  laser_rate_hz: 10.0
  camera_rate_hz: 2.0
  camera:
    distortion: [-0.05, 0.01, 0.0, 0.0, 0.0]

route:
  speed: 0.5
  turn_rate: 0.5
  start_yaw: 0.0
  waypoints:
    - {x: 3.4, y: 4.4}
    - {x: 15.6, y: 4.4}
    - {x: 15.6, y: 11.2}
    - {x: 3.4, y: 11.2}
    - {x: 3.4, y: 4.4, yaw: 0.0}
    - {x: 6.0, y: 4.4}
