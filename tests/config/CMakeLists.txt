# react_config_tests: every example under config/ loads, and malformed files give the documented
# error text (docs/configuration.md).
react_test(react_config_tests
  SOURCES
    error_test.cpp
    reader_test.cpp
    fleet_test.cpp
    vehicle_test.cpp
    planner_test.cpp
    planner_options_test.cpp
    map_test.cpp
    scenario_test.cpp
    system_test.cpp
    examples_test.cpp
  DEPS react_config
  LABELS config)

# The example maps' PNGs are decoded with libpng to check that scenarios start in free space.
target_link_libraries(react_config_tests PRIVATE PNG::PNG)
