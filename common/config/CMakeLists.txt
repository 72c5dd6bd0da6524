# react_config: YAML configuration (fleet, vehicle, planner, scenario, map metadata, system) loaded
# into plain structs with validation. yaml-cpp stays private: it never appears in public headers.
react_library(react_config
  SOURCES
    src/error.cpp
    src/reader.cpp
    src/fleet.cpp
    src/vehicle.cpp
    src/planner.cpp
    src/planner_options.cpp
    src/vehicle_options.cpp
    src/map.cpp
    src/scenario.cpp
    src/system.cpp
  DEPS react_core react_formation react_planning react_vehicle
  PRIVATE_DEPS yaml-cpp)
