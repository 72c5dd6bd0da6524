# react.yaml naming a fleet file that does not exist (tests/config/system_test.cpp).
fleet_file: no_such_fleet.yaml
vehicle_file: ../../../config/vehicle.yaml
planner_file: ../../../config/planner.yaml
