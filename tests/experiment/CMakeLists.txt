# react_experiment_tests: the in-process harness runs the paper's scenarios and generated scenes
# (Monte Carlo) end to end, in simulated time (deterministic, so the assertions are on the runs'
# metrics, never on speed).
react_test(react_experiment_tests
  SOURCES experiment_test.cpp montecarlo_test.cpp
  DEPS react_experiment_core react_config nlohmann_json::nlohmann_json
  LABELS experiment
  # Not a DDS test, but it keeps a core busy for seconds: sharing the DDS lock keeps it from
  # running beside the real-time multi-process tests (tests/system), which it would slow down.
  RESOURCE_LOCK dds_domain)

# The short Monte Carlo batch (30 generated scenes over every family, seed 1, as README's
# table): minutes of simulated runs on every core, so a test of its own with a longer timeout.
react_test(react_montecarlo_batch_tests
  SOURCES montecarlo_batch_test.cpp
  DEPS react_experiment_core react_config
  LABELS "experiment;montecarlo"
  TIMEOUT 1500
  RESOURCE_LOCK dds_domain)
