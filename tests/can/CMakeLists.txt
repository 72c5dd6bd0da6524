# CAN transport tests.
#
# react_can_tests: everything that runs on any host (frames, filters, error-frame decoding,
# candump format, the UDP bus within one process).
react_test(react_can_tests
  SOURCES
    frame_test.cpp
    event_test.cpp
    candump_test.cpp
    udp_wire_test.cpp
    udp_bus_test.cpp
    options_test.cpp
  DEPS react_can react_config
  LABELS can)

# The UDP bus between two processes: this one and react_can_udp_peer.
react_executable(react_can_udp_peer SOURCES udp_peer.cpp DEPS react_can)
react_test(react_can_multiprocess_tests
  SOURCES udp_multiprocess_test.cpp
  DEPS react_can react_test_support
  LABELS "can;multiprocess")
target_compile_definitions(react_can_multiprocess_tests
                           PRIVATE REACT_CAN_UDP_PEER="$<TARGET_FILE:react_can_udp_peer>")
add_dependencies(react_can_multiprocess_tests react_can_udp_peer)

# SocketCAN on real vcan interfaces. This host kernel may have no CAN at all, so the binary runs
# through tools/uml/run_in_uml.sh: natively where vcan works, otherwise inside user-mode Linux
# (DEVELOPERS.md, "CAN on vcan"). One CTest test runs the whole binary in one boot; its cases
# are not discovered separately (that would boot once per case, and discovery itself runs the
# binary on the host). The runner fails, not skips, when neither way works.
react_executable(react_can_vcan_tests
  SOURCES socketcan_vcan_test.cpp
  DEPS react_can react_test_support GTest::gtest GTest::gtest_main)
add_test(NAME can.vcan
         COMMAND bash ${PROJECT_SOURCE_DIR}/tools/uml/run_in_uml.sh --vcan vcan0,vcan1 --
                 $<TARGET_FILE:react_can_vcan_tests>)
set_tests_properties(can.vcan PROPERTIES
  LABELS "can;can_vcan"
  # UML boots a kernel with a 512 MiB memory file; two at once are slow and gain nothing.
  RESOURCE_LOCK uml
  TIMEOUT 900)
