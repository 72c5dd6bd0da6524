# Obstacle-rich navigation (paper Sec. V-C, Fig. formation_navigation_dense): five robots in an
# interlaced three-column formation cross a dense field of static obstacles, each robot seeing
# them with its (simulated) LiDAR. Reference: docs/configuration.md ("scenarios/NAME.yaml").

name: obstacle_rich
description: Five robots keep their formation through a dense field of static obstacles.
map: ../maps/obstacle_field/map.yaml
duration_s: 90

robots:
  - {id: 1, pose: [2.0, 3.4, 0.0]}
  - {id: 2, pose: [2.0, 4.6, 0.0]}
  - {id: 3, pose: [1.7, 4.0, 0.0]}
  - {id: 4, pose: [1.4, 3.4, 0.0]}
  - {id: 5, pose: [1.4, 4.6, 0.0]}

route:
  waypoints: [[1.7, 4.0], [14.5, 4.0]]
  speed: 0.4

goal:
  position: [14.5, 4.0]
  tolerance: 0.3

formation:
  lateral_spacing: 0.6
  longitudinal_spacing: 0.3
  safety_margin: 0.1
  initial_columns: 3

obstacles:
  static:
    - {type: circle, center: [4.2, 4.3], radius: 0.25}
    - {type: circle, center: [5.0, 3.0], radius: 0.2}
    - {type: box, center: [5.6, 5.1], size: [0.6, 0.4], yaw: 0.3}
    - {type: circle, center: [6.3, 4.0], radius: 0.3}
    - {type: box, center: [7.1, 2.7], size: [0.5, 0.5]}
    - {type: circle, center: [7.5, 5.0], radius: 0.25}
    - {type: circle, center: [8.4, 3.6], radius: 0.2}
    - {type: circle, center: [8.8, 1.8], radius: 0.3}
    - {type: box, center: [9.1, 4.7], size: [0.4, 0.8], yaw: 0.6}
    - {type: circle, center: [9.9, 3.1], radius: 0.3}
    - {type: circle, center: [10.6, 4.3], radius: 0.25}
    - {type: box, center: [11.4, 5.3], size: [0.5, 0.5], yaw: 0.785}
    - {type: circle, center: [11.9, 3.4], radius: 0.2}
    - {type: circle, center: [12.6, 4.6], radius: 0.3}
    - {type: box, center: [6.5, 6.6], size: [1.0, 0.3]}
    - {type: box, center: [10.5, 1.5], size: [0.8, 0.3], yaw: -0.4}
  dynamic: []
