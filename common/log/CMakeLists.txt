# react_log: spdlog configuration (glog's lines, Ceres', routed into it) and a rate limiter for
# log lines.
react_library(react_log
  SOURCES src/logging.cpp
  DEPS react_core spdlog::spdlog glog::glog)
