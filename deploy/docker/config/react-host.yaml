# react.yaml of deploy/docker/docker-compose.yml (host network, shared IPC): the installed
# configuration (/etc/react) with Fast DDS shared memory between the containers, which share
# the host's IPC namespace and /dev/shm.
fleet_file: ../fleet.yaml
vehicle_file: ../vehicle.yaml
planner_file: ../planner.yaml
dds:
  profiles_file: ../dds/shared_memory.xml
