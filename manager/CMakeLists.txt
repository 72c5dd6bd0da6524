# react_manager_core: the manager's logic (issue 6), pure and time-driven: the formation
# reference along the route, the navigable width over the map and tracked obstacles, the column
# decision with hysteresis (paper Sec. II-B) and the TCF-R2T assignment (Sec. III) into the
# react/formation message, among the robots whose agents are there (membership). No DDS, threads or clock; the process wrapper comes on top.
# from_config.cpp converts a scenario (react_config) into its options.
react_library(react_manager_core
  SOURCES
    src/navigable_width.cpp
    src/formation_manager.cpp
    src/membership.cpp
    src/from_config.cpp
  DEPS react_core react_formation react_assignment Eigen3::Eigen
  PRIVATE_DEPS react_config)

# react_manager_node: FormationManager wired to DDS (the process's object); react_manager: the
# thin main.
react_library(react_manager_node
  SOURCES src/manager_node.cpp
  DEPS react_manager_core react_dds react_config
  PRIVATE_DEPS spdlog::spdlog)
react_executable(react_manager
  SOURCES main.cpp
  DEPS react_manager_node react_app react_log spdlog::spdlog CLI11::CLI11)
