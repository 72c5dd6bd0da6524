# react_sim_tests: the simulator core (map loading, scripted obstacles, LiDAR and its free-space
# jumps, metrics, run summary) against hand computation on synthetic grids and the example map.
react_test(react_sim_tests
  SOURCES
    map_test.cpp
    scripted_obstacles_test.cpp
    lidar_test.cpp
    free_space_test.cpp
    metrics_test.cpp
    run_summary_test.cpp
  DEPS react_sim_core PNG::PNG nlohmann_json::nlohmann_json
  LABELS sim)
