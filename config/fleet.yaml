# The fleet: every robot, and how its drives are reached over CAN.
# Reference: docs/configuration.md ("fleet.yaml").
#
# The example is the paper's seven robots on the user-space CAN bus over UDP loopback (bus: udp),
# so it runs on any host; each robot has its own bus named react-can<id>. On the real robots set
# bus: socketcan and the kernel interface name (can0, at most 15 characters).

name: react-fleet          # required, non-empty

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
