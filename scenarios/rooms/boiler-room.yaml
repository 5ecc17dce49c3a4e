# A boiler room beyond the catalogue: 7 x 5 x 3 m with a boiler, a thin pipe
# bridge at 1.1 m across the whole room (the flight must pass over or under
# it), a crate stacked on a crate and a frame of a post and a bar. Written and
# first flown after the vision loop's rules were settled (bench/RESULTS.md).
# Obstacles unseen at start; walls 0.30 m outside the bounds.
name: boiler-room
description: "7 x 5 x 3 m boiler room: boiler, pipe bridge at 1.1 m, crate stack, frame"
bounds: {min: [0, 0, 0], max: [7, 5, 3]}
light: {direction: [0.5, 0.3, -1.0], ambient: 0.4}
objects:
  - {name: floor, type: plane, center: [3.5, 2.5, 0], size: [7.6, 5.6], normal: [0, 0, 1],
     material: {kind: concrete, color: [0.5, 0.5, 0.5], scale_m: 1.0}}
  - {name: ceiling, type: plane, center: [3.5, 2.5, 3], size: [7.6, 5.6], normal: [0, 0, -1],
     material: {kind: noise, color: [0.8, 0.8, 0.8], scale_m: 1.0}}
  - {name: wall_south, type: plane, center: [3.5, -0.3, 1.5], size: [7.6, 3], normal: [0, 1, 0],
     material: {kind: brick, color: [0.6, 0.34, 0.26], scale_m: 1.0}}
  - {name: wall_north, type: plane, center: [3.5, 5.3, 1.5], size: [7.6, 3], normal: [0, -1, 0],
     material: {kind: concrete, color: [0.6, 0.6, 0.58], scale_m: 1.0}}
  - {name: wall_west, type: plane, center: [-0.3, 2.5, 1.5], size: [5.6, 3], normal: [1, 0, 0],
     material: {kind: concrete, color: [0.55, 0.55, 0.6], scale_m: 1.0}}
  - {name: wall_east, type: plane, center: [7.3, 2.5, 1.5], size: [5.6, 3], normal: [-1, 0, 0],
     material: {kind: painted_metal, color: [0.4, 0.5, 0.45], scale_m: 1.0}}
  - {name: boiler, type: cylinder, center: [3.6, 3.3, 1.0], radius: 0.7, length: 2.0, axis: z,
     material: {kind: painted_metal, color: [0.7, 0.2, 0.15], scale_m: 0.5}}
  - {name: pipe_bridge, type: cylinder, center: [2.2, 2.5, 1.1], radius: 0.06, length: 5.0, axis: y,
     material: {kind: rust, color: [0.5, 0.28, 0.12], scale_m: 0.3}}
  - {name: crate_low, type: box, center: [5.0, 1.2, 0.4], size: [0.8, 0.8, 0.8], yaw_deg: 15,
     material: {kind: noise, color: [0.6, 0.45, 0.25], scale_m: 0.5}}
  - {name: crate_top, type: box, center: [5.0, 1.2, 1.0], size: [0.5, 0.5, 0.4], yaw_deg: 30,
     material: {kind: rust, color: [0.55, 0.3, 0.15], scale_m: 0.5}}
  - {name: frame_post, type: box, center: [1.2, 1.6, 1.0], size: [0.1, 0.1, 2.0],
     material: {kind: painted_metal, color: [0.8, 0.7, 0.1], scale_m: 0.3}}
  - {name: frame_bar, type: box, center: [1.2, 1.2, 1.95], size: [0.1, 0.9, 0.1],
     material: {kind: painted_metal, color: [0.8, 0.7, 0.1], scale_m: 0.3}}
mission:
  task: inspect
  start: [0.50, 0.50, 0.90, 0]
  target: [6.40, 2.60, 1.00, 30]
  speed: {min_mps: 0.1, max_mps: 0.3}
perception: {visibility_horizon_m: 0, known_map: false}
