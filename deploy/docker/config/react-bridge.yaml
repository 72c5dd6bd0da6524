# react.yaml of deploy/docker/docker-compose.bridge.yml (a bridge network, each container its
# own host): UDP only (shared memory does not cross containers without shared IPC), and the
# robots' user-space CAN buses broadcast on the network (fleet-bridge.yaml).
fleet_file: fleet-bridge.yaml
vehicle_file: ../vehicle.yaml
planner_file: ../planner.yaml
dds:
  profiles_file: ../dds/udp_only.xml
