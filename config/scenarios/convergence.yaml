# Formation convergence (paper Sec. V-C): seven robots start scattered at one end of the 9 m x 5 m
# arena and converge to the interlaced three-column formation while it moves down the arena.
# Reference: docs/configuration.md ("scenarios/NAME.yaml"). World frame = the map's, [m] and [rad].

name: convergence              # required, non-empty
description: >-
  Seven robots converge from scattered start poses to an interlaced three-column formation.
map: ../maps/open_arena/map.yaml  # optional, relative to this file; must exist
duration_s: 60                 # time limit of the run [s], > 0

robots:                        # required; ids unique and in the fleet; pose = [x, y, theta]
  - {id: 1, pose: [0.8, 1.3, 0.4]}
  - {id: 2, pose: [1.0, 3.8, -0.5]}
  - {id: 3, pose: [1.6, 2.6, 0.0]}
  - {id: 4, pose: [0.5, 2.4, 0.1]}
  - {id: 5, pose: [2.0, 1.5, 0.3]}
  - {id: 6, pose: [1.8, 3.5, -0.2]}
  - {id: 7, pose: [1.1, 2.0, 0.2]}

route:                         # reference path of the formation's virtual centre
  waypoints: [[1.5, 2.5], [7.6, 2.5]]  # >= 2 points [x, y]
  speed: 0.3                   # [m/s], > 0

goal:
  position: [7.6, 2.5]         # [x, y] of the virtual centre
  tolerance: 0.3               # [m], > 0; default 0.3

formation:                     # optional; the values below are the defaults
  lateral_spacing: 0.6         # between columns [m], > 0
  longitudinal_spacing: 0.3    # between consecutive (interlaced) rows [m], > 0
  safety_margin: 0.1           # added to the robot size when fitting columns [m], >= 0
  initial_columns: 3           # >= 1, <= number of robots

obstacles:                     # optional
  static: []                   # list of {type: circle, center, radius} | {type: box, center, size, yaw}
  dynamic: []                  # list of {id, radius, waypoints, speed, start_s, loop}
