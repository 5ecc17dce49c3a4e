# The paper's simulated physical inspection (section 2, Table 2, Fig. 6 left): move to
# a pose facing a vertical wall at 0.50 m (approach), dock, slide in contact along a
# 2.25 m straight line (p-inspect), undock. The wall's face is the plane x = 4.0 m;
# the line runs horizontally on it from (4.0, 1.875, 1.2) to (4.0, 4.125, 1.2).
# surface.normal gives the wall's outward normal (-x) for docking (the format has no
# pinspect-specific normal key). Contact speeds: 0.02 to 0.05 m/s. Start hovering at
# (1.0, 1.875, 1.2, 0 deg), facing the wall.
name: wall-pi
description: "wall with a 2.25 m straight line; approach at 0.50 m, dock, slide 2.25 m in contact, undock"
bounds: {min: [0, 0, 0.3], max: [4.0, 6, 3]}
light: {direction: [0.6, -0.3, -1.0], ambient: 0.4}
objects:
  - {name: floor, type: plane, center: [2.5, 3, 0], size: [7, 8], normal: [0, 0, 1],
     material: {kind: concrete, color: [0.5, 0.5, 0.48], scale_m: 1.0}}
  - {name: wall, type: box, center: [4.15, 3, 1.75], size: [0.3, 7, 3.5],
     material: {kind: concrete, color: [0.62, 0.6, 0.55], scale_m: 1.0}}
  - {name: back, type: plane, center: [-1.0, 3, 1.75], size: [7, 3.5], normal: [1, 0, 0],
     material: {kind: noise, color: [0.6, 0.6, 0.6], scale_m: 1.0}}
mission:
  task: pinspect
  start: [1.0, 1.875, 1.2, 0]
  line: {start: [4.0, 1.875, 1.2], end: [4.0, 4.125, 1.2]}
  surface: {center: [4.0, 3.0, 1.2], normal: [-1, 0, 0]}
  standoff_m: 0.50
  speed: {min_mps: 0.02, max_mps: 0.05}
perception: {visibility_horizon_m: 0, known_map: false}
