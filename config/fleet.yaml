# The fleet: every robot, and how its drives are reached over CAN.
# Reference: docs/configuration.md ("fleet.yaml").
#
# The example is the paper's seven robots on the user-space CAN bus over UDP loopback (bus: udp),
# so it runs on any host; each robot has its own bus named react-can<id>. On the real robots set
# bus: socketcan and the kernel interface name (can0, at most 15 characters).

name: react-fleet          # required, non-empty

# Every robot's two CiA 402 drives (traction: profile velocity, steering: profile position) and
# how the agent's CANopen driver talks to them. Optional; the values below are the defaults.
# A robot's own `drives:` map overrides any of these keys for that robot.
drives:
  master_node: 127                  # the agent's node id (heartbeat 0x77F), != the drive nodes
  wheel_radius: 0.03                # [m], > 0
  gear_ratio: 10.0                  # motor revolutions per wheel revolution, > 0
  traction_counts_per_radian: 1000.0   # encoder counts per MOTOR radian, > 0
  steering_counts_per_radian: 10000.0  # encoder counts per radian of steering angle, > 0
  max_speed: 1.0                    # [m/s], > 0: commands are clamped, the drive limits too
  max_acceleration: 2.0             # [m/s^2], > 0: profile acceleration and deceleration
  quick_stop_deceleration: 6.0      # [m/s^2], > 0
  max_steering_angle: 0.5           # [rad], in (0, pi/2): also the software position limits
  max_steering_rate: 3.0            # [rad/s], > 0: profile velocity of the steering
  max_steering_acceleration: 30.0   # [rad/s^2], > 0
  heartbeat_period_ms: 20           # 1..65535: the agent's and each drive's heartbeat
  heartbeat_timeout_ms: 60          # 1..65535, > heartbeat_period_ms: lost heartbeat after
  pdo_period_ms: 10                 # 1..1000: RPDO cycle and TPDO event timer (20 ms, the
                                    # controller's period, adds up to 10 ms of command and
                                    # feedback delay: obstacle_rich then jammed in 3 of 3 runs)
  sdo_timeout_ms: 100               # 1..60000: per SDO request during configuration
  command_timeout_ms: 100           # 1..60000: control loop silent this long -> quick stop

robots:                    # required, 1..256 robots; ids >= 1 and unique, names unique
  - id: 1
    name: robot1           # default "robot<id>"
    can:
      bus: udp             # socketcan (default) | udp
      interface: react-can1
      traction_node: 1     # CANopen node id 1..127, default 1
      steering_node: 2     # CANopen node id 1..127, != traction_node, default 2
  - id: 2
    name: robot2
    can: {bus: udp, interface: react-can2, traction_node: 1, steering_node: 2}
  - id: 3
    name: robot3
    can: {bus: udp, interface: react-can3, traction_node: 1, steering_node: 2}
  - id: 4
    name: robot4
    can: {bus: udp, interface: react-can4, traction_node: 1, steering_node: 2}
  - id: 5
    name: robot5
    can: {bus: udp, interface: react-can5, traction_node: 1, steering_node: 2}
  - id: 6
    name: robot6
    can: {bus: udp, interface: react-can6, traction_node: 1, steering_node: 2}
  - id: 7
    name: robot7
    can: {bus: udp, interface: react-can7, traction_node: 1, steering_node: 2}
