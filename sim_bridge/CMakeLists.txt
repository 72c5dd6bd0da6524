# react_sim_core: the simulator's logic as a pure library (no DDS, threads or clock: the caller
# passes the time): the map from map.yaml + PNG, the scripted dynamic obstacles, the 2-D LiDAR
# and the ground-truth metrics. The react_sim_bridge process wraps it.
react_library(react_sim_core
  SOURCES
    src/map.cpp
    src/scripted_obstacles.cpp
    src/lidar.cpp
    src/metrics.cpp
  DEPS react_core react_config react_vehicle react_formation Eigen3::Eigen
  PRIVATE_DEPS PNG::PNG)
