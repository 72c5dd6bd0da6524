# The vehicle model shared by planner, controller and simulator: an Ackermann robot as a
# kinematic bicycle with actuator limits. Reference: docs/configuration.md ("vehicle.yaml").
# Every key is optional; the values below are the defaults (the paper's robots).

dimensions:
  length: 0.22                 # [m], > 0
  width: 0.19                  # [m], > 0
  height: 0.13                 # [m], > 0

wheelbase: 0.15                # L [m], > 0 and <= dimensions.length

limits:
  max_speed: 1.0               # v_max [m/s], > 0
  max_acceleration: 2.0        # a_max [m/s^2], > 0
  max_steering_angle: 0.5      # delta_max [rad], in (0, pi/2); kappa_max = tan(delta_max) / L
  max_steering_rate: 3.0       # [rad/s], > 0

actuators:                     # first-order lag of the drives; 0 = none
  speed_time_constant: 0.1     # [s], >= 0
  steering_time_constant: 0.05 # [s], >= 0
