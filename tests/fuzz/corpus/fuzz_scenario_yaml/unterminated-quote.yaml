name: wall-vi
description: "wall with a 1.50 x 1.00 m surface; approach at 0.50 m and scan it in 0.50 m steps
bounds: {min: [0, 0, 0.3], max: [4.0, 6, 3]}
light: {direction: [0.6, -0.3, -1.0], ambient: 0.4}
objects:
  - {name: floor, type: plane, center: [2.5, 3, 0], size: [7, 8], normal: [0, 0, 1],
     material: {kind: concrete, color: [0.5, 0.5, 0.48], scale_m: 1.0}}
  - {name: wall, type: box, center: [4.15, 3, 1.75], size: [0.3, 7, 3.5],
     material: {kind: brick, color: [0.62, 0.32, 0.25], scale_m: 1.0}}
  - {name: back, type: plane, center: [-1.0, 3, 1.75], size: [7, 3.5], normal: [1, 0, 0],
     material: {kind: noise, color: [0.6, 0.6, 0.6], scale_m: 1.0}}
mission:
  task: vinspect
  start: [1.0, 3.0, 1.2, 0]
  surface: {center: [4.0, 3.0, 1.5], normal: [-1, 0, 0], width_m: 1.5, height_m: 1.0}
  standoff_m: 0.50
  scan_step_m: 0.50
  speed: {min_mps: 0.1, max_mps: 0.3}
perception: {visibility_horizon_m: 0, known_map: false}
