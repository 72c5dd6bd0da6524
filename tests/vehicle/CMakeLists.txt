# react_vehicle_tests: the bicycle model (limits, lag step responses, integration order), the
# flatness map (circle and line round trips, near-zero speed, curvature limit), the tracking
# controller in closed loop with the model in simulated time (lateral RMS on a curvy MINCO
# reference, convergence from an offset, starting from rest in a turn), the footprint distances and
# the AEB (head-on, crossing, false alarms, hysteresis, driving off after a stop, stale states).
# react_config only to check that VehicleOptions' defaults are config/vehicle.yaml's.
react_test(react_vehicle_tests
  SOURCES
    options_test.cpp
    bicycle_model_test.cpp
    flatness_test.cpp
    tracking_controller_test.cpp
    footprint_test.cpp
    aeb_test.cpp
  DEPS react_vehicle react_trajectory react_config
  LABELS vehicle)
