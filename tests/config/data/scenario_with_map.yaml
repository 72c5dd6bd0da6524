# A scenario whose map path is relative to this file (tests/config/scenario_test.cpp).
name: with_map
description: Uses the tiny test map.
map: tiny_map/map.yaml
duration_s: 5
robots: [{id: 1, pose: [0, 0, 0]}]
route: {waypoints: [[0, 0], [1, 0]], speed: 0.1}
goal: {position: [1, 0]}
formation: {initial_columns: 1}
