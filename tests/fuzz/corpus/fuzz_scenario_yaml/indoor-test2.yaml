# The paper's real-world Test 2 (section 2): the room of indoor-test1 with fewer,
# simpler obstacles, unseen at start. Inspect (3.80, 3.50, 0.50, 90 deg) from
# (0.40, 0.40, 0.50, 0 deg) at 0.1 to 0.3 m/s. Bounds are the space the vehicle
# centre may use; the walls stand 0.30 m outside them.
name: indoor-test2
description: "4 x 4 x 3 m room, three simple obstacles unseen at start; Inspect (3.8, 3.5, 0.5, 90)"
bounds: {min: [0, 0, 0], max: [4, 4, 3]}
light: {direction: [-0.4, -0.6, -1.0], ambient: 0.4}
objects:
  - {name: floor, type: plane, center: [2, 2, 0], size: [4.6, 4.6], normal: [0, 0, 1],
     material: {kind: concrete, color: [0.55, 0.55, 0.52], scale_m: 1.0}}
  - {name: ceiling, type: plane, center: [2, 2, 3], size: [4.6, 4.6], normal: [0, 0, -1],
     material: {kind: noise, color: [0.8, 0.8, 0.8], scale_m: 1.0}}
  - {name: wall_south, type: plane, center: [2, -0.3, 1.5], size: [4.6, 3], normal: [0, 1, 0],
     material: {kind: brick, color: [0.62, 0.32, 0.25], scale_m: 1.0}}
  - {name: wall_north, type: plane, center: [2, 4.3, 1.5], size: [4.6, 3], normal: [0, -1, 0],
     material: {kind: brick, color: [0.60, 0.35, 0.28], scale_m: 1.0}}
  - {name: wall_west, type: plane, center: [-0.3, 2, 1.5], size: [4.6, 3], normal: [1, 0, 0],
     material: {kind: concrete, color: [0.65, 0.63, 0.6], scale_m: 1.0}}
  - {name: wall_east, type: plane, center: [4.3, 2, 1.5], size: [4.6, 3], normal: [-1, 0, 0],
     material: {kind: painted_metal, color: [0.35, 0.45, 0.6], scale_m: 1.0}}
  - {name: crate, type: box, center: [1.9, 1.7, 0.5], size: [0.8, 0.8, 1.0],
     material: {kind: rust, color: [0.55, 0.3, 0.15], scale_m: 0.5}}
  - {name: column, type: cylinder, center: [2.9, 2.9, 1.5], radius: 0.2, length: 3.0, axis: z,
     material: {kind: concrete, color: [0.7, 0.7, 0.68], scale_m: 0.5}}
  - {name: cabinet, type: box, center: [0.8, 3.2, 0.6], size: [0.6, 0.5, 1.2],
     material: {kind: painted_metal, color: [0.3, 0.5, 0.35], scale_m: 0.5}}
mission:
  task: inspect
  start: [0.40, 0.40, 0.50, 0]
  target: [3.80, 3.50, 0.50, 90]
  speed: {min_mps: 0.1, max_mps: 0.3}
perception: {visibility_horizon_m: 0, known_map: false}
