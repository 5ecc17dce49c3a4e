# The paper's simulated plant (low complexity, low visibility: 4 obstacles, 15 m horizon; section 2, Table 2): a 100 x 100 x 50 m
# space, Inspect (90, 90, 5, 90 deg) starting from hovering at (5, 5, 5, 0 deg) at 0.1 to
# 0.5 m/s. A known map revealed within the visibility horizon: obstacles beyond it are
# detected on the fly and cause replanning. Obstacles stand on the straight line from
# the start to the target so that the first plan (made with what is visible at the
# start) must be repaired. The vessel north of the target is the inspected structure.
# Bounds start at z = 1 m: the planner never goes near the ground.
name: plant-LL
description: "plant 100 x 100 x 50 m, 4 obstacles, 15 m visibility horizon; Inspect (90, 90, 5, 90)"
bounds: {min: [0, 0, 1], max: [100, 100, 50]}
light: {direction: [-0.3, -0.5, -1.0], ambient: 0.45}
objects:
  - {name: ground, type: plane, center: [50, 50, 0], size: [110, 110], normal: [0, 0, 1],
     material: {kind: concrete, color: [0.45, 0.47, 0.42], scale_m: 4.0}}
  - {name: vessel, type: box, center: [90, 94, 6], size: [8, 3, 12],
     material: {kind: painted_metal, color: [0.7, 0.7, 0.72], scale_m: 2.0}}
  - {name: tank_1, type: cylinder, center: [27, 27, 15], radius: 4, length: 30, axis: z, material: {kind: rust, color: [0.55, 0.3, 0.15], scale_m: 2.0}}
  - {name: hall_1, type: box, center: [49, 50, 15], size: [10, 7, 30], yaw_deg: 45, material: {kind: concrete, color: [0.6, 0.6, 0.58], scale_m: 3.0}}
  - {name: tank_2, type: cylinder, center: [71, 71, 15], radius: 4, length: 30, axis: z, material: {kind: painted_metal, color: [0.3, 0.45, 0.6], scale_m: 2.0}}
  - {name: stack_1, type: box, center: [38, 68, 15], size: [5, 5, 30], material: {kind: concrete, color: [0.6, 0.6, 0.58], scale_m: 3.0}}
mission:
  task: inspect
  start: [5, 5, 5, 0]
  target: [90, 90, 5, 90]
  speed: {min_mps: 0.1, max_mps: 0.5}
perception: {visibility_horizon_m: 15, known_map: true}
