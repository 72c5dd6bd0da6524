# react_assignment: the robot-to-target assignment of formation generation (paper Sec. III).
# Pure: grid problem and cost model, the independent conflict checker, TCF-R2T (time-expanded
# network + min-cost max-flow) and the Hungarian-based baseline (Hungarian + A* + Murty).
react_library(react_assignment
  SOURCES
    src/conflict_checker.cpp
    src/flow_network.cpp
    src/grid_astar.cpp
    src/grid_problem.cpp
    src/hungarian.cpp
    src/hungarian_baseline.cpp
    src/murty.cpp
    src/tcf_r2t.cpp
    src/time_expanded_network.cpp
  DEPS react_core Eigen3::Eigen)
