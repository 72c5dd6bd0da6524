# The multi-process simulation in containers, host network and shared IPC: the sim_bridge, the
# manager and the agents of config/scenarios/transition.yaml's seven robots, over Fast DDS shared
# memory (the containers share the host's IPC namespace and /dev/shm) and the robots' user-space
# CAN buses on the host's loopback. The same processes and flags as
# tools/launch/run_simulation.sh (tests/system/compose_test.cpp).
#   docker-compose -f deploy/docker/docker-compose.yml up --build \
#     --abort-on-container-exit --exit-code-from sim_bridge   # all stop when the run ends
# The run's metrics.json lands in the volume react-run (/var/lib/react/run).
version: "3.8"

x-react: &react
  image: react-fleet:latest
  build:
    context: ../..
    dockerfile: deploy/docker/Dockerfile
  network_mode: host
  ipc: host
  environment:
    REACT_DOMAIN_ID: ${REACT_DOMAIN_ID:-0}
    REACT_CONFIG: /etc/react/docker/react-host.yaml
  init: true
  stop_grace_period: 15s

# A process is healthy while its samples are on the bus (react_inspect, in its container).
x-health: &health
  interval: 10s
  timeout: 8s
  retries: 3
  start_period: 20s

services:
  sim_bridge:
    <<: *react
    command: [react_sim_bridge, --config, /etc/react/docker/react-host.yaml, --log-level, info,
              --scenario, /etc/react/scenarios/transition.yaml, --output, /var/lib/react/run,
              --max-duration, "0"]
    volumes: [react-run:/var/lib/react/run]
    healthcheck:
      <<: *health
      test: [CMD, timeout, "5", react_inspect, echo, react/robot_state, --count, "1"]
  manager:
    <<: *react
    command: [react_manager, --config, /etc/react/docker/react-host.yaml, --log-level, info,
              --scenario, /etc/react/scenarios/transition.yaml,
              --state, /var/lib/react/manager.state]
    healthcheck:
      <<: *health
      test: [CMD, timeout, "5", react_inspect, echo, react/formation, --count, "1"]
  agent1:
    <<: *react
    command: [react_agent, --config, /etc/react/docker/react-host.yaml, --log-level, info, --robot-id, "1"]
    healthcheck:
      <<: *health
      test: [CMD, timeout, "5", react_inspect, echo, react/agent_status, --key, "1", --count, "1"]
  agent2:
    <<: *react
    command: [react_agent, --config, /etc/react/docker/react-host.yaml, --log-level, info, --robot-id, "2"]
    healthcheck:
      <<: *health
      test: [CMD, timeout, "5", react_inspect, echo, react/agent_status, --key, "2", --count, "1"]
  agent3:
    <<: *react
    command: [react_agent, --config, /etc/react/docker/react-host.yaml, --log-level, info, --robot-id, "3"]
    healthcheck:
      <<: *health
      test: [CMD, timeout, "5", react_inspect, echo, react/agent_status, --key, "3", --count, "1"]
  agent4:
    <<: *react
    command: [react_agent, --config, /etc/react/docker/react-host.yaml, --log-level, info, --robot-id, "4"]
    healthcheck:
      <<: *health
      test: [CMD, timeout, "5", react_inspect, echo, react/agent_status, --key, "4", --count, "1"]
  agent5:
    <<: *react
    command: [react_agent, --config, /etc/react/docker/react-host.yaml, --log-level, info, --robot-id, "5"]
    healthcheck:
      <<: *health
      test: [CMD, timeout, "5", react_inspect, echo, react/agent_status, --key, "5", --count, "1"]
  agent6:
    <<: *react
    command: [react_agent, --config, /etc/react/docker/react-host.yaml, --log-level, info, --robot-id, "6"]
    healthcheck:
      <<: *health
      test: [CMD, timeout, "5", react_inspect, echo, react/agent_status, --key, "6", --count, "1"]
  agent7:
    <<: *react
    command: [react_agent, --config, /etc/react/docker/react-host.yaml, --log-level, info, --robot-id, "7"]
    healthcheck:
      <<: *health
      test: [CMD, timeout, "5", react_inspect, echo, react/agent_status, --key, "7", --count, "1"]

volumes:
  react-run:
