# react_core: the Eigen-based domain types every library shares (not the IDL types).
configure_file(include/react/core/version.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/include/react/core/version.hpp @ONLY)
react_library(react_core
  SOURCES src/trajectory.cpp src/agent_status.cpp src/scan.cpp
  DEPS Eigen3::Eigen)
target_include_directories(react_core PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/include)
