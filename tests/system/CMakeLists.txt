# react_system_tests: the four scenarios as the multi-process system over Fast DDS (real
# processes, real CAN buses in user space), against their ground truth and the in-process
# harness. Each run takes its scenario's time in real time (20-90 s). Shares the DDS lock: no
# other DDS test runs beside it.
react_test(react_system_tests
  SOURCES system_run.cpp system_test.cpp
  DEPS react_test_support react_experiment_core react_config nlohmann_json::nlohmann_json
  LABELS system
  RESOURCE_LOCK dds_domain)
# The processes the launcher starts.
add_dependencies(react_system_tests react_agent react_manager react_sim_bridge)

# react_cli_tests: every executable's --help, --version, --config and --log-level, and bad
# command-line input refused with exit code 2 and a message naming it.
react_test(react_cli_tests
  SOURCES cli_test.cpp
  DEPS react_test_support react_core
  LABELS cli)
add_dependencies(react_cli_tests react_agent react_manager react_sim_bridge react_inspect
                 react_experiment react_bench)
