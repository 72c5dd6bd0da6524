# CANopen / CiA 402 tests, all in simulated time (assertions never depend on real time; waits for
# frames in flight are bounded by a generous 60 s).
#
# react_canopen_tests: the codecs, the 402 state machine, the SDO client, the motor model, the
# virtual drive and the driver over an in-memory loopback bus, the fleet file's drives as driver
# options, and the issue's driver <-> drive scenarios (scenarios.hpp) over both the loopback bus
# and react_can's real user-space UDP bus.
add_library(react_canopen_test_rig STATIC sim.cpp rig.cpp scenarios.cpp)
target_link_libraries(react_canopen_test_rig PUBLIC react_canopen GTest::gtest
                      PRIVATE react_warnings)

react_test(react_canopen_tests
  SOURCES
    codec_test.cpp
    cia402_test.cpp
    sdo_client_test.cpp
    motor_model_test.cpp
    virtual_drive_test.cpp
    driver_test.cpp
    fleet_options_test.cpp
    scenario_test.cpp
  DEPS react_canopen react_canopen_test_rig react_config
  LABELS canopen)

# The same scenarios over SocketCAN on a real vcan interface. This host kernel may have no CAN at
# all, so the binary runs through tools/uml/run_in_uml.sh (tests/can does the same): natively
# where vcan works, otherwise inside user-mode Linux (DEVELOPERS.md, "CAN on vcan"). One CTest
# test runs the whole binary in one boot; its cases are not discovered separately (that would
# boot once per case, and discovery itself would run the binary on the host). The runner fails,
# not skips, when neither way works.
react_executable(react_canopen_vcan_tests
  SOURCES vcan_test.cpp
  DEPS react_canopen react_canopen_test_rig GTest::gtest GTest::gtest_main)
add_test(NAME canopen.vcan
         COMMAND ${PROJECT_SOURCE_DIR}/tools/uml/run_in_uml.sh --vcan vcan0 --
                 $<TARGET_FILE:react_canopen_vcan_tests>)
set_tests_properties(canopen.vcan PROPERTIES
  LABELS "canopen;can_vcan"
  # UML boots a kernel with a 512 MiB memory file; two at once are slow and gain nothing, and
  # natively the vcan tests must not share an interface at the same time.
  RESOURCE_LOCK uml
  TIMEOUT 900
  ENVIRONMENT "REACT_VCAN_INTERFACES=vcan0")
