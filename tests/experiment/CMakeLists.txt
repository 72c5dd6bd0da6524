# react_experiment_tests: the in-process harness runs a paper scenario end to end, in simulated
# time (deterministic, so the assertions are on the scenario's metrics, never on speed).
react_test(react_experiment_tests
  SOURCES experiment_test.cpp
  DEPS react_experiment_core react_config
  LABELS experiment
  # Not a DDS test, but it keeps a core busy for seconds: sharing the DDS lock keeps it from
  # running beside the real-time multi-process tests (tests/system), which it would slow down.
  RESOURCE_LOCK dds_domain)
