# react_trajectory: MINCO minimum-jerk (s = 3) planar trajectories, c = M(q, T) by a banded
# solve in O(M), closed-form jerk energy and its gradients, adjoint gradient propagation to
# (q, T), and the positive time map T = f(tau) (paper Sec. IV-A). Pure: Eigen and core types.
react_library(react_trajectory
  SOURCES
    src/banded_lu.cpp
    src/minco.cpp
    src/time_map.cpp
  DEPS react_core Eigen3::Eigen)
