# react_sim_core: the simulator's logic as a pure library (no DDS, threads or clock: the caller
# passes the time): the map from map.yaml + PNG, the scripted dynamic obstacles, the 2-D LiDAR
# and the ground-truth metrics. The react_sim_bridge process wraps it.
react_library(react_sim_core
  SOURCES
    src/map.cpp
    src/scripted_obstacles.cpp
    src/free_space.cpp
    src/lidar.cpp
    src/metrics.cpp
    src/run_recorder.cpp
    src/run_summary.cpp
  DEPS react_core react_config react_vehicle react_formation react_render Eigen3::Eigen
  PRIVATE_DEPS PNG::PNG nlohmann_json::nlohmann_json ${OpenCV_LIBS})
# react_sim_bridge_node: the simulator core wired to DDS and to the robots' CAN buses (the
# process's object); react_sim_bridge: the thin main.
react_library(react_sim_bridge_node
  SOURCES src/sim_bridge.cpp
  DEPS react_sim_core react_dds react_render
  PRIVATE_DEPS react_can react_canopen react_vehicle spdlog::spdlog)
react_executable(react_sim_bridge
  SOURCES main.cpp
  DEPS react_sim_bridge_node react_render react_app react_config spdlog::spdlog CLI11::CLI11)

add_subdirectory(render)
