# plant-HH four times over: the plant's nine obstacles and its pipe tiled 2 x 2
# at offsets (0, 0), (100, 0), (0, 100), (100, 100) m on a 200 x 200 x 50 m site
# (ground plane 230 x 230 m), the same mission as plant-HH: (5, 5, 5, 0 deg) to
# (90, 90, 5, 90 deg). For the planner's map-size check in bench/RESULTS.md
# (`asv bench plan --scenario bench/data/plant-HH-200.yaml`).
name: plant-HH-200
description: "plant-HH tiled 2 x 2 on 200 x 200 x 50 m; Inspect (90, 90, 5, 90)"
bounds: {min: [0, 0, 0], max: [200, 200, 50]}
light: {direction: [-0.5, -0.3, -1.0], ambient: 0.45}
objects:
  - {name: ground, type: plane, center: [100, 100, 0], size: [230, 230], normal: [0, 0, 1],
     material: {kind: concrete, color: [0.5, 0.5, 0.47], scale_m: 4.0}}
  - {name: tank_a_0, type: cylinder, center: [30, 28, 8], radius: 6, length: 16, axis: z,
     material: {kind: painted_metal, color: [0.8, 0.8, 0.75], scale_m: 3.0}}
  - {name: tank_a_1, type: cylinder, center: [130, 28, 8], radius: 6, length: 16, axis: z,
     material: {kind: painted_metal, color: [0.8, 0.8, 0.75], scale_m: 3.0}}
  - {name: tank_a_2, type: cylinder, center: [30, 128, 8], radius: 6, length: 16, axis: z,
     material: {kind: painted_metal, color: [0.8, 0.8, 0.75], scale_m: 3.0}}
  - {name: tank_a_3, type: cylinder, center: [130, 128, 8], radius: 6, length: 16, axis: z,
     material: {kind: painted_metal, color: [0.8, 0.8, 0.75], scale_m: 3.0}}
  - {name: tank_b_0, type: cylinder, center: [45, 47, 10], radius: 7, length: 20, axis: z,
     material: {kind: painted_metal, color: [0.55, 0.6, 0.7], scale_m: 3.0}}
  - {name: tank_b_1, type: cylinder, center: [145, 47, 10], radius: 7, length: 20, axis: z,
     material: {kind: painted_metal, color: [0.55, 0.6, 0.7], scale_m: 3.0}}
  - {name: tank_b_2, type: cylinder, center: [45, 147, 10], radius: 7, length: 20, axis: z,
     material: {kind: painted_metal, color: [0.55, 0.6, 0.7], scale_m: 3.0}}
  - {name: tank_b_3, type: cylinder, center: [145, 147, 10], radius: 7, length: 20, axis: z,
     material: {kind: painted_metal, color: [0.55, 0.6, 0.7], scale_m: 3.0}}
  - {name: building_a_0, type: box, center: [62, 58, 8], size: [16, 12, 16], yaw_deg: 20,
     material: {kind: brick, color: [0.6, 0.35, 0.28], scale_m: 3.0}}
  - {name: building_a_1, type: box, center: [162, 58, 8], size: [16, 12, 16], yaw_deg: 20,
     material: {kind: brick, color: [0.6, 0.35, 0.28], scale_m: 3.0}}
  - {name: building_a_2, type: box, center: [62, 158, 8], size: [16, 12, 16], yaw_deg: 20,
     material: {kind: brick, color: [0.6, 0.35, 0.28], scale_m: 3.0}}
  - {name: building_a_3, type: box, center: [162, 158, 8], size: [16, 12, 16], yaw_deg: 20,
     material: {kind: brick, color: [0.6, 0.35, 0.28], scale_m: 3.0}}
  - {name: tank_c_0, type: cylinder, center: [76, 79, 6], radius: 5, length: 12, axis: z,
     material: {kind: rust, color: [0.55, 0.32, 0.18], scale_m: 2.0}}
  - {name: tank_c_1, type: cylinder, center: [176, 79, 6], radius: 5, length: 12, axis: z,
     material: {kind: rust, color: [0.55, 0.32, 0.18], scale_m: 2.0}}
  - {name: tank_c_2, type: cylinder, center: [76, 179, 6], radius: 5, length: 12, axis: z,
     material: {kind: rust, color: [0.55, 0.32, 0.18], scale_m: 2.0}}
  - {name: tank_c_3, type: cylinder, center: [176, 179, 6], radius: 5, length: 12, axis: z,
     material: {kind: rust, color: [0.55, 0.32, 0.18], scale_m: 2.0}}
  - {name: building_b_0, type: box, center: [22, 72, 6], size: [14, 10, 12], yaw_deg: -10,
     material: {kind: concrete, color: [0.62, 0.6, 0.58], scale_m: 3.0}}
  - {name: building_b_1, type: box, center: [122, 72, 6], size: [14, 10, 12], yaw_deg: -10,
     material: {kind: concrete, color: [0.62, 0.6, 0.58], scale_m: 3.0}}
  - {name: building_b_2, type: box, center: [22, 172, 6], size: [14, 10, 12], yaw_deg: -10,
     material: {kind: concrete, color: [0.62, 0.6, 0.58], scale_m: 3.0}}
  - {name: building_b_3, type: box, center: [122, 172, 6], size: [14, 10, 12], yaw_deg: -10,
     material: {kind: concrete, color: [0.62, 0.6, 0.58], scale_m: 3.0}}
  - {name: chimney_0, type: cylinder, center: [84, 40, 15], radius: 2, length: 30, axis: z,
     material: {kind: concrete, color: [0.55, 0.52, 0.5], scale_m: 2.0}}
  - {name: chimney_1, type: cylinder, center: [184, 40, 15], radius: 2, length: 30, axis: z,
     material: {kind: concrete, color: [0.55, 0.52, 0.5], scale_m: 2.0}}
  - {name: chimney_2, type: cylinder, center: [84, 140, 15], radius: 2, length: 30, axis: z,
     material: {kind: concrete, color: [0.55, 0.52, 0.5], scale_m: 2.0}}
  - {name: chimney_3, type: cylinder, center: [184, 140, 15], radius: 2, length: 30, axis: z,
     material: {kind: concrete, color: [0.55, 0.52, 0.5], scale_m: 2.0}}
  - {name: pipe_rack_a_0, type: box, center: [50, 15, 9], size: [40, 2.5, 2], yaw_deg: 0,
     material: {kind: rust, color: [0.5, 0.3, 0.15], scale_m: 2.0}}
  - {name: pipe_rack_a_1, type: box, center: [150, 15, 9], size: [40, 2.5, 2], yaw_deg: 0,
     material: {kind: rust, color: [0.5, 0.3, 0.15], scale_m: 2.0}}
  - {name: pipe_rack_a_2, type: box, center: [50, 115, 9], size: [40, 2.5, 2], yaw_deg: 0,
     material: {kind: rust, color: [0.5, 0.3, 0.15], scale_m: 2.0}}
  - {name: pipe_rack_a_3, type: box, center: [150, 115, 9], size: [40, 2.5, 2], yaw_deg: 0,
     material: {kind: rust, color: [0.5, 0.3, 0.15], scale_m: 2.0}}
  - {name: pipe_rack_b_0, type: cylinder, center: [13, 45, 9], radius: 0.8, length: 30, axis: y,
     material: {kind: rust, color: [0.5, 0.28, 0.12], scale_m: 2.0}}
  - {name: pipe_rack_b_1, type: cylinder, center: [113, 45, 9], radius: 0.8, length: 30, axis: y,
     material: {kind: rust, color: [0.5, 0.28, 0.12], scale_m: 2.0}}
  - {name: pipe_rack_b_2, type: cylinder, center: [13, 145, 9], radius: 0.8, length: 30, axis: y,
     material: {kind: rust, color: [0.5, 0.28, 0.12], scale_m: 2.0}}
  - {name: pipe_rack_b_3, type: cylinder, center: [113, 145, 9], radius: 0.8, length: 30, axis: y,
     material: {kind: rust, color: [0.5, 0.28, 0.12], scale_m: 2.0}}
  - {name: pipe_c_0, type: cylinder, center: [60, 90, 2], radius: 1.0, length: 24, axis: x,
     material: {kind: painted_metal, color: [0.7, 0.6, 0.2], scale_m: 2.0}}
  - {name: pipe_c_1, type: cylinder, center: [160, 90, 2], radius: 1.0, length: 24, axis: x,
     material: {kind: painted_metal, color: [0.7, 0.6, 0.2], scale_m: 2.0}}
  - {name: pipe_c_2, type: cylinder, center: [60, 190, 2], radius: 1.0, length: 24, axis: x,
     material: {kind: painted_metal, color: [0.7, 0.6, 0.2], scale_m: 2.0}}
  - {name: pipe_c_3, type: cylinder, center: [160, 190, 2], radius: 1.0, length: 24, axis: x,
     material: {kind: painted_metal, color: [0.7, 0.6, 0.2], scale_m: 2.0}}
mission:
  task: inspect
  start: [5, 5, 5, 0]
  target: [90, 90, 5, 90]
  speed: {min_mps: 0.1, max_mps: 0.5}
perception: {visibility_horizon_m: 25, known_map: true}
