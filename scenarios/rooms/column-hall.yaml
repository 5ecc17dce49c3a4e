# A hall beyond the catalogue: 6 x 6 x 3 m with a 3 x 2 grid of slender
# columns, a low crate row and a horizontal pipe at 1.0 m. Obstacles unseen at
# start; walls 0.30 m outside the bounds.
name: column-hall
description: "6 x 6 x 3 m hall: grid of slender columns, crates, pipe at 1.0 m; Inspect diagonally across"
bounds: {min: [0, 0, 0], max: [6, 6, 3]}
light: {direction: [-0.5, -0.3, -1.0], ambient: 0.4}
objects:
  - {name: floor, type: plane, center: [3, 3, 0], size: [6.6, 6.6], normal: [0, 0, 1],
     material: {kind: concrete, color: [0.55, 0.55, 0.52], scale_m: 1.0}}
  - {name: ceiling, type: plane, center: [3, 3, 3], size: [6.6, 6.6], normal: [0, 0, -1],
     material: {kind: noise, color: [0.8, 0.8, 0.8], scale_m: 1.0}}
  - {name: wall_south, type: plane, center: [3, -0.3, 1.5], size: [6.6, 3], normal: [0, 1, 0],
     material: {kind: concrete, color: [0.64, 0.62, 0.58], scale_m: 1.0}}
  - {name: wall_north, type: plane, center: [3, 6.3, 1.5], size: [6.6, 3], normal: [0, -1, 0],
     material: {kind: brick, color: [0.60, 0.35, 0.28], scale_m: 1.0}}
  - {name: wall_west, type: plane, center: [-0.3, 3, 1.5], size: [6.6, 3], normal: [1, 0, 0],
     material: {kind: brick, color: [0.62, 0.32, 0.25], scale_m: 1.0}}
  - {name: wall_east, type: plane, center: [6.3, 3, 1.5], size: [6.6, 3], normal: [-1, 0, 0],
     material: {kind: painted_metal, color: [0.35, 0.45, 0.6], scale_m: 1.0}}
  - {name: col_11, type: cylinder, center: [1.6, 2.0, 1.5], radius: 0.12, length: 3.0, axis: z,
     material: {kind: concrete, color: [0.7, 0.7, 0.68], scale_m: 0.4}}
  - {name: col_12, type: cylinder, center: [3.0, 2.0, 1.5], radius: 0.12, length: 3.0, axis: z,
     material: {kind: concrete, color: [0.7, 0.7, 0.68], scale_m: 0.4}}
  - {name: col_13, type: cylinder, center: [4.4, 2.0, 1.5], radius: 0.12, length: 3.0, axis: z,
     material: {kind: concrete, color: [0.7, 0.7, 0.68], scale_m: 0.4}}
  - {name: col_21, type: cylinder, center: [1.6, 4.0, 1.5], radius: 0.12, length: 3.0, axis: z,
     material: {kind: concrete, color: [0.7, 0.7, 0.68], scale_m: 0.4}}
  - {name: col_22, type: cylinder, center: [3.0, 4.0, 1.5], radius: 0.12, length: 3.0, axis: z,
     material: {kind: concrete, color: [0.7, 0.7, 0.68], scale_m: 0.4}}
  - {name: col_23, type: cylinder, center: [4.4, 4.0, 1.5], radius: 0.12, length: 3.0, axis: z,
     material: {kind: concrete, color: [0.7, 0.7, 0.68], scale_m: 0.4}}
  - {name: crates, type: box, center: [2.3, 3.0, 0.35], size: [1.2, 0.6, 0.7], yaw_deg: 15,
     material: {kind: rust, color: [0.55, 0.3, 0.15], scale_m: 0.5}}
  - {name: pipe_h, type: cylinder, center: [4.8, 3.0, 1.0], radius: 0.06, length: 6.0, axis: y,
     material: {kind: rust, color: [0.5, 0.28, 0.12], scale_m: 0.3}}
mission:
  task: inspect
  start: [0.50, 0.50, 1.20, 45]
  target: [5.40, 5.40, 1.20, 45]
  speed: {min_mps: 0.1, max_mps: 0.3}
perception: {visibility_horizon_m: 0, known_map: false}
