# Pop-up obstacle test (below T_b = 1 s: brake): a 10 x 4 x 3 m hall, GoTo from
# (0.5, 2.0, 1.0, 0 deg) to (9.5, 2.0, 1.0, 0 deg) at 0.1 to 0.3 m/s. A 0.6 x 0.6 x 2.2 m
# box appears on the straight path when the vehicle's time to collision with it falls to
# popup_ttc_s = 0.3 s (the brake / escape / replan policy of section 1.2, Fig. 4).
name: indoor-popup-brake
description: "hall with a pop-up obstacle at time to collision 0.3 s (brake expected)"
bounds: {min: [0, 0, 0.3], max: [10, 4, 2.7]}
light: {direction: [-0.4, -0.6, -1.0], ambient: 0.4}
objects:
  - {name: floor, type: plane, center: [5, 2, 0], size: [10.6, 4.6], normal: [0, 0, 1],
     material: {kind: concrete, color: [0.55, 0.55, 0.52], scale_m: 1.0}}
  - {name: ceiling, type: plane, center: [5, 2, 3], size: [10.6, 4.6], normal: [0, 0, -1],
     material: {kind: noise, color: [0.8, 0.8, 0.8], scale_m: 1.0}}
  - {name: wall_south, type: plane, center: [5, -0.3, 1.5], size: [10.6, 3], normal: [0, 1, 0],
     material: {kind: brick, color: [0.62, 0.32, 0.25], scale_m: 1.0}}
  - {name: wall_north, type: plane, center: [5, 4.3, 1.5], size: [10.6, 3], normal: [0, -1, 0],
     material: {kind: brick, color: [0.60, 0.35, 0.28], scale_m: 1.0}}
  - {name: wall_west, type: plane, center: [-0.3, 2, 1.5], size: [4.6, 3], normal: [1, 0, 0],
     material: {kind: concrete, color: [0.65, 0.63, 0.6], scale_m: 1.0}}
  - {name: wall_east, type: plane, center: [10.3, 2, 1.5], size: [4.6, 3], normal: [-1, 0, 0],
     material: {kind: painted_metal, color: [0.35, 0.45, 0.6], scale_m: 1.0}}
  - {name: popup, type: box, center: [6.0, 2.0, 1.1], size: [0.6, 0.6, 2.2], popup_ttc_s: 0.3,
     material: {kind: rust, color: [0.55, 0.3, 0.15], scale_m: 0.5}}
mission:
  task: goto
  start: [0.5, 2.0, 1.0, 0]
  target: [9.5, 2.0, 1.0, 0]
  speed: {min_mps: 0.1, max_mps: 0.3}
perception: {visibility_horizon_m: 0, known_map: true}
