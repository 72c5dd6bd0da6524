# react_can: CAN frame transport behind one CanBus interface: SocketCAN (raw sockets on a kernel
# interface) and a user-space bus over UDP on loopback for hosts without kernel CAN; candump log
# files. The CiA 402 / CANopen layer builds on it. Kernel and spdlog headers stay in src/.
react_library(react_can
  SOURCES
    src/frame.cpp
    src/filter.cpp
    src/event.cpp
    src/candump.cpp
    src/udp_wire.cpp
    src/posix.cpp
    src/socketcan_bus.cpp
    src/udp_bus.cpp
    src/bus.cpp
  DEPS react_core react_config
  PRIVATE_DEPS react_log)
