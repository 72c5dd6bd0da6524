# react_log: spdlog configuration and a rate limiter for log lines.
react_library(react_log
  SOURCES src/logging.cpp
  DEPS react_core spdlog::spdlog)
