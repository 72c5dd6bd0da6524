# react_inspect: list, echo and measure the fleet's DDS topics (DESIGN "Names of things users
# touch"). react_inspect_core holds the logic (sample formatting, rate and graph bookkeeping as
# pure functions tests call directly; the commands on top of react_dds); main.cpp is the
# command line.
react_library(react_inspect_core
  SOURCES
    src/commands.cpp
    src/echo.cpp
    src/format.cpp
    src/hz.cpp
    src/list.cpp
    src/rate_meter.cpp
    src/session.cpp
    src/topic_graph.cpp
    src/topics.cpp
  DEPS react_core react_dds react_app nlohmann_json::nlohmann_json
  PRIVATE_DEPS react_log spdlog::spdlog)
react_executable(react_inspect
  SOURCES main.cpp
  DEPS react_inspect_core react_app CLI11::CLI11)
