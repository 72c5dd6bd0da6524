# react_formation_tests: Laplacians, f_e and its gradient against finite differences, the
# interlaced structure and the column-count hysteresis (paper Sec. II, IV-C).
react_test(react_formation_tests
  SOURCES
    laplacian_test.cpp
    formation_error_test.cpp
    no_allocation_test.cpp
    interlaced_test.cpp
    column_selector_test.cpp
    route_reference_test.cpp
  DEPS react_formation react_allocation_counter
  LABELS formation)
