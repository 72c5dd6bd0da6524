# fleet.yaml of deploy/docker/docker-compose.bridge.yml: the seven robots of config/fleet.yaml
# (the drives' defaults), each robot's user-space CAN bus on the broadcast address of the
# compose network (172.28.0.0/16), so that the sim_bridge's virtual drives and each agent's
# driver, in containers of their own, hear each other.
name: react-fleet
robots:
  - {id: 1, name: robot1, can: {bus: udp, interface: react-can1, udp_address: 172.28.255.255}}
  - {id: 2, name: robot2, can: {bus: udp, interface: react-can2, udp_address: 172.28.255.255}}
  - {id: 3, name: robot3, can: {bus: udp, interface: react-can3, udp_address: 172.28.255.255}}
  - {id: 4, name: robot4, can: {bus: udp, interface: react-can4, udp_address: 172.28.255.255}}
  - {id: 5, name: robot5, can: {bus: udp, interface: react-can5, udp_address: 172.28.255.255}}
  - {id: 6, name: robot6, can: {bus: udp, interface: react-can6, udp_address: 172.28.255.255}}
  - {id: 7, name: robot7, can: {bus: udp, interface: react-can7, udp_address: 172.28.255.255}}
