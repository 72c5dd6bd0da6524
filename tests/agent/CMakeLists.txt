# react_agent_tests: the robot agent's classes; DriveSupervisor against the real CiA 402 driver
# and virtual drives on the UDP bus (tests/canopen's simulated-time rig).
react_test(react_agent_tests
  SOURCES drive_supervisor_test.cpp controller_test.cpp perception_test.cpp
          formation_planner_test.cpp
  DEPS react_agent_core react_canopen_test_rig
  LABELS agent)
target_include_directories(react_agent_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/canopen)

# AgentNode itself: its threads, real Fast DDS in this process and the UDP CAN bus.
react_test(react_agent_node_tests
  SOURCES agent_node_test.cpp
  DEPS react_agent_node react_test_support
  LABELS "agent;dds"
  RESOURCE_LOCK dds_domain)
