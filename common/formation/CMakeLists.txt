# react_formation: the graph-based formation description (Laplacians, the formation error f_e
# and its gradient) and the interlaced formation structure with its column-count hysteresis
# (paper Sec. II, IV-C), and the formation reference (the virtual centre along the route, the
# slots moving with it). Pure: Eigen and the core types only.
react_library(react_formation
  SOURCES
    src/result.cpp
    src/laplacian.cpp
    src/formation_error.cpp
    src/interlaced.cpp
    src/column_selector.cpp
    src/route_reference.cpp
    src/moving_formation.cpp
  DEPS react_core Eigen3::Eigen)
