# Dynamic obstacle avoidance (paper Sec. V-C, Fig. exp-dyn-obs-avoid): seven robots in an
# interlaced three-column formation overtake a slow robot-sized obstacle driving the same way,
# then converge back to the formation. Reference: docs/configuration.md ("scenarios/NAME.yaml").

name: dynamic_obstacle
description: Seven robots overtake a slow robot-sized obstacle driving the same way.
map: ../maps/open_arena/map.yaml
duration_s: 40

robots:                        # rows of 1, 2, 1, 2, 1 robots (interlaced three columns)
  - {id: 1, pose: [2.1, 2.5, 0.0]}
  - {id: 2, pose: [1.8, 1.9, 0.0]}
  - {id: 3, pose: [1.8, 3.1, 0.0]}
  - {id: 4, pose: [1.5, 2.5, 0.0]}
  - {id: 5, pose: [1.2, 1.9, 0.0]}
  - {id: 6, pose: [1.2, 3.1, 0.0]}
  - {id: 7, pose: [0.9, 2.5, 0.0]}

route:
  waypoints: [[1.5, 2.5], [7.6, 2.5]]
  speed: 0.3

goal:
  position: [7.6, 2.5]
  tolerance: 0.3

formation:
  lateral_spacing: 0.6
  longitudinal_spacing: 0.3
  safety_margin: 0.1
  initial_columns: 3

obstacles:
  static: []
  dynamic:
    - id: 1
      radius: 0.15             # [m]: a robot of the paper's size (0.22 m x 0.19 m)
      waypoints: [[3.2, 2.5], [8.3, 2.5]]  # in the middle column, ahead of the formation
      speed: 0.1               # [m/s]: a third of the formation's
      start_s: 0               # [s] after the start, >= 0; it waits at its first waypoint
      loop: false              # at the end: stop (false) or go round again (true)
