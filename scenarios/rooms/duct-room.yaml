# A service room beyond the catalogue: 6 x 4 x 3 m crossed by low ducts (a
# rectangular duct at 2.0-2.4 m and a round duct at 1.3 m), with thin vertical
# pipes and a cabinet. Obstacles unseen at start; walls 0.30 m outside the bounds.
name: duct-room
description: "6 x 4 x 3 m service room: low ducts, thin vertical pipes, cabinet; Inspect across the room"
bounds: {min: [0, 0, 0], max: [6, 4, 3]}
light: {direction: [0.4, -0.6, -1.0], ambient: 0.4}
objects:
  - {name: floor, type: plane, center: [3, 2, 0], size: [6.6, 4.6], normal: [0, 0, 1],
     material: {kind: concrete, color: [0.5, 0.5, 0.48], scale_m: 1.0}}
  - {name: ceiling, type: plane, center: [3, 2, 3], size: [6.6, 4.6], normal: [0, 0, -1],
     material: {kind: noise, color: [0.8, 0.8, 0.8], scale_m: 1.0}}
  - {name: wall_south, type: plane, center: [3, -0.3, 1.5], size: [6.6, 3], normal: [0, 1, 0],
     material: {kind: brick, color: [0.62, 0.32, 0.25], scale_m: 1.0}}
  - {name: wall_north, type: plane, center: [3, 4.3, 1.5], size: [6.6, 3], normal: [0, -1, 0],
     material: {kind: concrete, color: [0.6, 0.6, 0.58], scale_m: 1.0}}
  - {name: wall_west, type: plane, center: [-0.3, 2, 1.5], size: [4.6, 3], normal: [1, 0, 0],
     material: {kind: painted_metal, color: [0.35, 0.45, 0.6], scale_m: 1.0}}
  - {name: wall_east, type: plane, center: [6.3, 2, 1.5], size: [4.6, 3], normal: [-1, 0, 0],
     material: {kind: brick, color: [0.58, 0.36, 0.3], scale_m: 1.0}}
  - {name: duct_high, type: box, center: [3.0, 2.0, 2.2], size: [0.6, 4.6, 0.4],
     material: {kind: painted_metal, color: [0.75, 0.75, 0.78], scale_m: 0.5}}
  - {name: duct_round, type: cylinder, center: [4.3, 1.4, 1.3], radius: 0.18, length: 2.8, axis: y,
     material: {kind: painted_metal, color: [0.6, 0.62, 0.65], scale_m: 0.4}}
  - {name: pipe_v1, type: cylinder, center: [1.8, 1.2, 1.5], radius: 0.05, length: 3.0, axis: z,
     material: {kind: rust, color: [0.5, 0.28, 0.12], scale_m: 0.3}}
  - {name: pipe_v2, type: cylinder, center: [2.2, 2.8, 1.5], radius: 0.05, length: 3.0, axis: z,
     material: {kind: rust, color: [0.5, 0.28, 0.12], scale_m: 0.3}}
  - {name: cabinet, type: box, center: [5.0, 3.2, 0.8], size: [0.8, 0.6, 1.6],
     material: {kind: noise, color: [0.3, 0.45, 0.35], scale_m: 0.5}}
mission:
  task: inspect
  start: [0.40, 0.50, 0.80, 0]
  target: [5.50, 2.00, 0.80, 0]
  speed: {min_mps: 0.1, max_mps: 0.3}
perception: {visibility_horizon_m: 0, known_map: false}
