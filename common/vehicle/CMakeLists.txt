# react_vehicle: the robot below the planner (paper Sec. IV-B, IV-D (6)): the kinematic bicycle
# model with actuator limits and lag, differential flatness, the trajectory tracking controller
# and the AEB. Pure and deterministic (no threads, I/O or clock); the agent and the simulator
# own the loops.
react_library(react_vehicle
  SOURCES
    src/options.cpp
    src/footprint.cpp
    src/bicycle_model.cpp
    src/flatness.cpp
    src/tracking_controller.cpp
    src/aeb.cpp
  DEPS react_core Eigen3::Eigen)
