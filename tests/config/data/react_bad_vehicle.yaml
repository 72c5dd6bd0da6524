# react.yaml naming an invalid vehicle file (tests/config/system_test.cpp).
fleet_file: ../../../config/fleet.yaml
vehicle_file: bad_vehicle.yaml
planner_file: ../../../config/planner.yaml
