# react_experiment: the in-process harness (DESIGN layering rule 4). react_experiment_core runs a
# scenario with the same libraries as the processes, in simulated time; the executable is its
# command line.
react_library(react_experiment_core
  SOURCES src/experiment.cpp src/generator.cpp src/montecarlo.cpp
  DEPS react_config react_core react_sim_core react_render
  PRIVATE_DEPS react_agent_core react_manager_core react_planning react_vehicle react_formation
    nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads)
react_executable(react_experiment
  SOURCES main.cpp
  DEPS react_experiment_core react_render react_app react_config CLI11::CLI11)
