# A plant room beyond the catalogue: 8 x 5 x 3.5 m with a pipe rack (two bays
# of uprights under a horizontal beam and pipe run), two columns, a tank and a
# thin horizontal pipe at 1.6 m across the room. Obstacles unseen at start.
# Walls stand 0.30 m outside the bounds, as in the indoor catalogue rooms.
name: plant-room
description: "8 x 5 x 3.5 m plant room: pipe rack, columns, tank, thin pipe at 1.6 m; Inspect across the room"
bounds: {min: [0, 0, 0], max: [8, 5, 3.5]}
light: {direction: [-0.3, -0.5, -1.0], ambient: 0.45}
objects:
  - {name: floor, type: plane, center: [4, 2.5, 0], size: [8.6, 5.6], normal: [0, 0, 1],
     material: {kind: concrete, color: [0.55, 0.55, 0.52], scale_m: 1.0}}
  - {name: ceiling, type: plane, center: [4, 2.5, 3.5], size: [8.6, 5.6], normal: [0, 0, -1],
     material: {kind: noise, color: [0.8, 0.8, 0.8], scale_m: 1.0}}
  - {name: wall_south, type: plane, center: [4, -0.3, 1.75], size: [8.6, 3.5], normal: [0, 1, 0],
     material: {kind: concrete, color: [0.62, 0.6, 0.55], scale_m: 1.0}}
  - {name: wall_north, type: plane, center: [4, 5.3, 1.75], size: [8.6, 3.5], normal: [0, -1, 0],
     material: {kind: brick, color: [0.60, 0.35, 0.28], scale_m: 1.0}}
  - {name: wall_west, type: plane, center: [-0.3, 2.5, 1.75], size: [5.6, 3.5], normal: [1, 0, 0],
     material: {kind: painted_metal, color: [0.4, 0.5, 0.55], scale_m: 1.0}}
  - {name: wall_east, type: plane, center: [8.3, 2.5, 1.75], size: [5.6, 3.5], normal: [-1, 0, 0],
     material: {kind: concrete, color: [0.65, 0.63, 0.6], scale_m: 1.0}}
  # Pipe rack along x at y = 2.5: uprights, a beam at 2.2 m and a pipe run on it.
  - {name: rack_upright_w, type: box, center: [2.5, 2.5, 1.1], size: [0.15, 0.8, 2.2],
     material: {kind: rust, color: [0.5, 0.3, 0.15], scale_m: 0.4}}
  - {name: rack_upright_m, type: box, center: [3.7, 2.5, 1.1], size: [0.15, 0.8, 2.2],
     material: {kind: rust, color: [0.5, 0.3, 0.15], scale_m: 0.4}}
  - {name: rack_upright_e, type: box, center: [4.9, 2.5, 1.1], size: [0.15, 0.8, 2.2],
     material: {kind: rust, color: [0.5, 0.3, 0.15], scale_m: 0.4}}
  - {name: rack_beam, type: box, center: [3.7, 2.5, 2.25], size: [2.6, 0.8, 0.1],
     material: {kind: painted_metal, color: [0.7, 0.55, 0.1], scale_m: 0.5}}
  - {name: rack_pipes, type: box, center: [3.7, 2.5, 0.9], size: [2.6, 0.7, 0.35],
     material: {kind: rust, color: [0.45, 0.3, 0.2], scale_m: 0.3}}
  - {name: column_a, type: cylinder, center: [1.5, 4.0, 1.75], radius: 0.2, length: 3.5, axis: z,
     material: {kind: concrete, color: [0.7, 0.7, 0.68], scale_m: 0.5}}
  - {name: column_b, type: cylinder, center: [6.2, 1.2, 1.75], radius: 0.2, length: 3.5, axis: z,
     material: {kind: concrete, color: [0.7, 0.7, 0.68], scale_m: 0.5}}
  - {name: tank, type: cylinder, center: [6.6, 3.6, 0.7], radius: 0.5, length: 1.4, axis: z,
     material: {kind: painted_metal, color: [0.3, 0.45, 0.6], scale_m: 0.5}}
  - {name: thin_pipe, type: cylinder, center: [4.0, 1.0, 1.6], radius: 0.04, length: 7.4, axis: x,
     material: {kind: rust, color: [0.5, 0.25, 0.12], scale_m: 0.3}}
mission:
  task: inspect
  start: [0.50, 0.60, 1.00, 0]
  target: [7.40, 4.40, 1.20, 45]
  speed: {min_mps: 0.1, max_mps: 0.3}
perception: {visibility_horizon_m: 0, known_map: false}
