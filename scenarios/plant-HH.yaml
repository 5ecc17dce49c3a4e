# The paper's simulated industrial plant (section 2), variant HH: 9 obstacles
# (first H) and a 25 m visibility horizon (second H) on a known map. 100 x 100 x 50 m;
# the vehicle hovers at (5, 5, 5, 0 deg) and must Inspect (90, 90, 5, 90 deg) at
# 0.1 to 0.5 m/s. Tanks A, B, C and building A stand across the straight line
# from start to target; the pipe racks are elevated (9 m) above the 5 m flight level.
name: plant-HH
description: "100 x 100 x 50 m plant, 9 obstacles, 25 m horizon, known map; Inspect (90, 90, 5, 90)"
bounds: {min: [0, 0, 0], max: [100, 100, 50]}
light: {direction: [-0.5, -0.3, -1.0], ambient: 0.45}
objects:
  - {name: ground, type: plane, center: [50, 50, 0], size: [130, 130], normal: [0, 0, 1],
     material: {kind: concrete, color: [0.5, 0.5, 0.47], scale_m: 4.0}}
  - {name: tank_a, type: cylinder, center: [30, 28, 8], radius: 6, length: 16, axis: z,
     material: {kind: painted_metal, color: [0.8, 0.8, 0.75], scale_m: 3.0}}
  - {name: tank_b, type: cylinder, center: [45, 47, 10], radius: 7, length: 20, axis: z,
     material: {kind: painted_metal, color: [0.55, 0.6, 0.7], scale_m: 3.0}}
  - {name: building_a, type: box, center: [62, 58, 8], size: [16, 12, 16], yaw_deg: 20,
     material: {kind: brick, color: [0.6, 0.35, 0.28], scale_m: 3.0}}
  - {name: tank_c, type: cylinder, center: [76, 79, 6], radius: 5, length: 12, axis: z,
     material: {kind: rust, color: [0.55, 0.32, 0.18], scale_m: 2.0}}
  - {name: building_b, type: box, center: [22, 72, 6], size: [14, 10, 12], yaw_deg: -10,
     material: {kind: concrete, color: [0.62, 0.6, 0.58], scale_m: 3.0}}
  - {name: chimney, type: cylinder, center: [84, 40, 15], radius: 2, length: 30, axis: z,
     material: {kind: concrete, color: [0.55, 0.52, 0.5], scale_m: 2.0}}
  - {name: pipe_rack_a, type: box, center: [50, 15, 9], size: [40, 2.5, 2], yaw_deg: 0,
     material: {kind: rust, color: [0.5, 0.3, 0.15], scale_m: 2.0}}
  - {name: pipe_rack_b, type: cylinder, center: [13, 45, 9], radius: 0.8, length: 30, axis: y,
     material: {kind: rust, color: [0.5, 0.28, 0.12], scale_m: 2.0}}
  - {name: pipe_c, type: cylinder, center: [60, 90, 2], radius: 1.0, length: 24, axis: x,
     material: {kind: painted_metal, color: [0.7, 0.6, 0.2], scale_m: 2.0}}
mission:
  task: inspect
  start: [5, 5, 5, 0]
  target: [90, 90, 5, 90]
  speed: {min_mps: 0.1, max_mps: 0.5}
perception: {visibility_horizon_m: 25, known_map: true}
