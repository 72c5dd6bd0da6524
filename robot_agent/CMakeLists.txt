# react_agent_core: the robot agent's logic as classes tests can drive (the process, its loops
# and DDS come with the running system). Pure: no threads, no clock, no I/O.
react_library(react_agent_core
  SOURCES src/drive_supervisor.cpp src/controller.cpp src/formation_planner.cpp src/perception.cpp
  DEPS react_core react_vehicle react_canopen react_planning react_formation)

# react_agent_node: the core classes wired to DDS and the CAN bus, with the planner and control
# threads (the process's object); react_agent: the thin main.
react_library(react_agent_node
  SOURCES src/agent_node.cpp
  DEPS react_agent_core react_dds react_can react_canopen react_planning
  PRIVATE_DEPS react_log spdlog::spdlog)
react_executable(react_agent
  SOURCES main.cpp
  DEPS react_agent_node react_app react_config react_can react_canopen spdlog::spdlog
       CLI11::CLI11)
