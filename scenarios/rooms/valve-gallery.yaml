# A valve gallery beyond the catalogue: 8 x 3.5 x 3 m, cut by a brick partition
# whose only opening is a 1.0 x 2.0 m doorway under a lintel, a pipe along the
# north wall, a valve, a column and a low pipe across the way at 0.7 m. Written
# and first flown after the vision loop's rules were settled (bench/RESULTS.md).
# Obstacles unseen at start; walls 0.30 m outside the bounds.
name: valve-gallery
description: "8 x 3.5 x 3 m gallery: partition with doorway, wall pipes, valves, column"
bounds: {min: [0, 0, 0], max: [8, 3.5, 3]}
light: {direction: [-0.4, 0.5, -1.0], ambient: 0.42}
objects:
  - {name: floor, type: plane, center: [4, 1.75, 0], size: [8.6, 4.1], normal: [0, 0, 1],
     material: {kind: concrete, color: [0.52, 0.5, 0.48], scale_m: 1.0}}
  - {name: ceiling, type: plane, center: [4, 1.75, 3], size: [8.6, 4.1], normal: [0, 0, -1],
     material: {kind: noise, color: [0.8, 0.8, 0.8], scale_m: 1.0}}
  - {name: wall_south, type: plane, center: [4, -0.3, 1.5], size: [8.6, 3], normal: [0, 1, 0],
     material: {kind: concrete, color: [0.62, 0.6, 0.55], scale_m: 1.0}}
  - {name: wall_north, type: plane, center: [4, 3.8, 1.5], size: [8.6, 3], normal: [0, -1, 0],
     material: {kind: brick, color: [0.6, 0.35, 0.28], scale_m: 1.0}}
  - {name: wall_west, type: plane, center: [-0.3, 1.75, 1.5], size: [4.1, 3], normal: [1, 0, 0],
     material: {kind: painted_metal, color: [0.4, 0.5, 0.55], scale_m: 1.0}}
  - {name: wall_east, type: plane, center: [8.3, 1.75, 1.5], size: [4.1, 3], normal: [-1, 0, 0],
     material: {kind: concrete, color: [0.65, 0.63, 0.6], scale_m: 1.0}}
  - {name: partition_s, type: box, center: [4.0, 0.7, 1.5], size: [0.2, 1.4, 3.0],
     material: {kind: brick, color: [0.58, 0.36, 0.3], scale_m: 1.0}}
  - {name: partition_n, type: box, center: [4.0, 3.05, 1.5], size: [0.2, 1.3, 3.0],
     material: {kind: brick, color: [0.58, 0.36, 0.3], scale_m: 1.0}}
  - {name: lintel, type: box, center: [4.0, 1.9, 2.5], size: [0.2, 1.2, 1.0],
     material: {kind: brick, color: [0.58, 0.36, 0.3], scale_m: 1.0}}
  - {name: wall_pipe_n, type: cylinder, center: [2.0, 3.3, 1.4], radius: 0.08, length: 3.6, axis: x,
     material: {kind: rust, color: [0.5, 0.28, 0.12], scale_m: 0.3}}
  - {name: valve, type: box, center: [6.0, 0.35, 1.0], size: [0.3, 0.3, 0.4],
     material: {kind: painted_metal, color: [0.2, 0.3, 0.7], scale_m: 0.3}}
  - {name: column, type: cylinder, center: [6.0, 2.0, 1.5], radius: 0.18, length: 3.0, axis: z,
     material: {kind: concrete, color: [0.7, 0.7, 0.68], scale_m: 0.5}}
  - {name: low_pipe, type: cylinder, center: [1.8, 1.5, 0.7], radius: 0.05, length: 2.5, axis: y,
     material: {kind: rust, color: [0.5, 0.25, 0.12], scale_m: 0.3}}
mission:
  task: inspect
  start: [0.50, 1.00, 1.00, 0]
  target: [7.40, 2.50, 1.00, 0]
  speed: {min_mps: 0.1, max_mps: 0.3}
perception: {visibility_horizon_m: 0, known_map: false}
