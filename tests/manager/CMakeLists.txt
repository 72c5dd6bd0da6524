# react_manager_tests: the manager's logic with simulated time: the
# navigable width over a synthetic corridor, the column decision and TCF-R2T into a formation.
react_test(react_manager_tests
  SOURCES
    navigable_width_test.cpp
    formation_manager_test.cpp
  DEPS react_manager_core react_assignment react_config
  LABELS manager)

# ManagerNode itself, restarted: real Fast DDS in this process.
react_test(react_manager_node_tests
  SOURCES manager_node_test.cpp
  DEPS react_manager_node react_test_support
  LABELS "manager;dds"
  RESOURCE_LOCK dds_domain)
