# react_trajectory_tests: the banded LU against a dense solve, MINCO boundary conditions,
# interior points and continuity, closed-form energy against quadrature, gradients against
# finite differences, bad input, the time map, and no allocation on the hot path.
react_test(react_trajectory_tests
  SOURCES
    banded_lu_test.cpp
    minco_test.cpp
    time_map_test.cpp
    no_allocation_test.cpp
  DEPS react_trajectory react_allocation_counter
  LABELS trajectory)
