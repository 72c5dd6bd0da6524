# react_canopen: CANopen (a CiA 301 subset) and the CiA 402 drive profile on top of react_can:
# pure codecs for NMT, heartbeat, SYNC, expedited SDO, PDO and EMCY frames; the 402 state
# machine (device and master side); the robot agent's driver for its traction and steering
# drives; and a virtual CiA 402 drive for the simulator and the tests. Time-driven: no threads,
# no clock inside (the caller passes time in).
react_library(react_canopen
  SOURCES
    src/protocol.cpp
    src/nmt.cpp
    src/sdo.cpp
    src/emcy.cpp
    src/pdo.cpp
    src/cia402.cpp
    src/scaling.cpp
    src/motor_model.cpp
    src/node.cpp
    src/sdo_client.cpp
    src/drive_link.cpp
    src/driver.cpp
    src/virtual_drive.cpp
    src/virtual_drive_sdo.cpp
    src/fleet_options.cpp
  DEPS react_can react_config react_core)
