# Formation transition (paper Sec. V-C, Fig. exp-transition): seven robots of the paper's size in
# the 9 m x 5 m arena; the passage narrows to 1.6 m in the middle section, so the formation goes
# from three columns to two and back to three; a robot-sized obstacle crosses its path after the
# narrowing.
# Reference: docs/configuration.md ("scenarios/NAME.yaml").

name: transition
description: >-
  Three columns to two through a narrowing and back to three, with a crossing dynamic obstacle.
map: ../maps/narrowing_arena/map.yaml
duration_s: 60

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
  speed: 0.25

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
      radius: 0.15
      waypoints: [[7.0, 4.4], [7.0, 0.6]]  # crosses the formation's way out of the narrowing
      speed: 0.2
      # Started while the formation is in the narrowing, it crosses the front robots' way from
      # 15 s to 18 s, 1.5 m past the narrowing's exit: they yield and go on. (Started at 12 s
      # it crossed at 19 to 25 s, through the rear robots' goal slots as they arrived there and
      # the formation went back to three columns: robots that braked in its way were hit in
      # about half of the multi-process runs, an open problem.)
      start_s: 6
      loop: false
