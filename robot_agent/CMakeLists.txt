# react_agent_core: the robot agent's logic as classes tests can drive (the process, its loops
# and DDS come with the running system). Pure: no threads, no clock, no I/O.
react_library(react_agent_core
  SOURCES src/drive_supervisor.cpp src/controller.cpp
  DEPS react_core react_vehicle react_canopen)
