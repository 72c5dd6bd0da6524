# react_system_run: runs a scenario as the multi-process system from a test (system_run.hpp),
# in the foreground or in the background (tests/interop inspects a running fleet).
add_library(react_system_run STATIC system_run.cpp)
target_include_directories(react_system_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(react_system_run PUBLIC react_test_support nlohmann_json::nlohmann_json
                      PRIVATE react_config react_warnings)
target_compile_definitions(react_system_run PRIVATE REACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           REACT_BINARY_DIR="${PROJECT_BINARY_DIR}")
# The processes the launcher starts.
add_dependencies(react_system_run react_agent react_manager react_sim_bridge)

# react_system_tests: the four scenarios as the multi-process system over Fast DDS (real
# processes, real CAN buses in user space), against their ground truth and the in-process
# harness. Each run takes its scenario's time in real time (20-90 s). Shares the DDS lock: no
# other DDS test runs beside it.
react_test(react_system_tests
  SOURCES system_test.cpp
  DEPS react_system_run react_experiment_core react_config react_dds react_app
  LABELS system
  RESOURCE_LOCK dds_domain)

# react_service_tests: deploy/: the systemd units (systemd-analyze verify), each process as a
# Type=notify service (READY=1, the watchdog, STOPPING=1) on a notify socket of the test's own,
# the Debian package, and the compose files against tools/launch/run_simulation.sh.
react_test(react_service_tests
  SOURCES service_test.cpp units_test.cpp compose_test.cpp
  DEPS react_system_run react_test_support react_config yaml-cpp
  LABELS system)

# react_cli_tests: every executable's --help, --version, --config and --log-level, and bad
# command-line input refused with exit code 2 and a message naming it.
react_test(react_cli_tests
  SOURCES cli_test.cpp
  DEPS react_test_support react_core
  LABELS cli)
add_dependencies(react_cli_tests react_agent react_manager react_sim_bridge react_inspect
                 react_experiment react_bench)
