# JSTP, the per-robot joint spatio-temporal trajectory planner (paper Sec. IV, eq.
# equ-optimization). Reference: docs/configuration.md ("planner.yaml").
# Every key is optional; the values below are the defaults.

rate_hz: 20                    # replanning rate [Hz], > 0 (paper Sec. IV-D)
continuity_tolerance_mps: 0.3  # a plan starts from the previous plan's velocity and acceleration
                               #   while the robot's is within this [m/s], >= 0 (0: from the
                               #   measured state, which at rest never gets a robot going)

horizon:
  duration_s: 4.0              # initial total duration T_Sigma [s], > 0 (longer for a goal
                               #   farther than 0.85 max_speed covers in it)
  pieces: 8                    # M quintic pieces, 2..64
  samples_per_piece: 8         # K samples per piece for the penalty terms, >= 1

# lambda: the collision terms an order of magnitude above the others (paper Sec. IV-D).
weights:
  inter: 10000                 # P_inter, inter-robot collision, >= 0
  obs: 10000                   # P_obs, static and dynamic obstacles, >= 0
  dyn: 1000                    # P_dyn, speed / acceleration / curvature limits, >= 0
  form: 100                    # P_form, formation error ||L - L*||_F^2, >= 0
  ctrl: 1                      # P_ctrl, integral of squared jerk, >= 0
  time: 10                     # P_time, total duration, >= 0

collision:
  d_thr_wmr: 0.35              # inter-robot safety threshold [m], > 0
  d_thr_obs: 0.30              # obstacle safety threshold [m], > 0
  inter_robot_b: 0.7           # b of E = diag(1, b), in (0, 1): more lateral clearance

formation:
  a: 1.0                       # a of W = diag(a, 1) in the edge weights, > 0
  laplacian: normalized        # normalized (scale-free) | plain
  neighbours: 8                # each robot's formation graph: itself and the 8 robots with the
                               #   nearest slots, >= 0; 0 = all (the paper's complete graph).
                               #   The same graph for up to 9 robots; bounds the cost beyond.

solver:                        # Ceres line-search L-BFGS
  max_iterations: 20           # >= 1, warm-started every cycle; every solve uses them all, so
                               #   the plan time is about proportional: 15 take 18-25 % less for a
                               #   slightly slower formation (DEVELOPERS.md, 2026-12-22)
  time_cap_ms: 20              # [ms], > 0 and < 1000 / rate_hz
  function_tolerance: 1.0e-10  # >= 0
  gradient_tolerance: 1.0e-6   # >= 0
  lbfgs_memory: 8              # L-BFGS rank, >= 1

safety:                        # explicit collision check before a plan is used
  check_step_s: 0.02           # [s], > 0 and <= horizon.duration_s
  check_horizon_s: 1.5         # [s] ahead, >= 0 (0 = the whole plan): the plan is replaced every
                               #   cycle and its later part checked again before it is reached;
                               #   3 x the 0.5 s a stop from full speed takes
  severity_time_s: 0.5         # [s], > 0: plans are ranked by how unsafe they are, the worst
                               #   breach's depth / (time until it + this)
  obstacle_horizon_s: 4.0      # [s], >= 0: tracked obstacles are checked this far ahead (a plan
                               #   that stands in the way of one coming later is unsafe now)

publication:                   # which new plans go on react/trajectory (send on delta)
  tolerance_m: 0.02            # [m], >= 0: a plan within this of the last one sent over the
                               #   window is not sent (the others keep that one; 0 = send all)
  window_s: 1.5                # [s], > 0: how far ahead the two are compared
  max_interval_s: 0.15         # [s], in (0, 0.2): sent at least this often (trajectory deadline)

recovery:                      # a robot held at rest or facing the wrong way
  max_slow_down: 1.25          # >= 1 (1 = never): a candidate from rest refused for the speed or
                               #   acceleration limit is taken slowed down in time by up to this
  back_out_after_s: 1.0        # [s], >= 0 (0 = never): a robot at rest, its candidates refused
                               #   this long (the last for an obstacle's clearance), backs
                               #   straight up
  back_out_distance_m: 0.2     # [m], > 0: by this much
  back_out_speed_mps: 0.2      # [m/s], in (0, 0.3]: at this peak speed (the controller reverses
                               #   at up to 0.3 m/s)
  turn_around_distance_m: 1.0  # [m], >= 0 (0 = never): a robot reversing towards a goal farther
                               #   behind it than this, moving away, brakes and turns round
                               #   forward
  turn_around_after_s: 1.0     # [s], > 0: once it has reversed this long
  turn_around_speed_mps: 0.5   # [m/s], > 0: at this peak speed at most

give_way:                      # a robot at its slot makes room for one held off its own
  distance_m: 0.3              # [m], > 0: a robot within this of its slot is at it
  room_m: 0.25                 # [m], >= 0 (0 = never): it keeps this much more than d_thr_wmr
                               #   from a robot held off its slot, its goal moved out as far
  after_s: 2.0                 # [s], >= 0: once that robot has stood off its slot this long
