# react_dds: the Fast DDS adapter. Participant from XML profiles or defaults, typed publishers
# and subscribers with each topic's QoS, IDL <-> domain conversion with validation. Fast DDS
# headers stay in src/ (and conversion.hpp's generated types), out of widely included headers.
react_library(react_dds
  SOURCES
    src/conversion.cpp
    src/events.cpp
    src/instantiations.cpp
    src/participant.cpp
    src/qos.cpp
    src/robot_filter.cpp
    src/sample_file.cpp
    src/topics.cpp
    src/validation.cpp
  DEPS react_core react_msgs
  PRIVATE_DEPS react_log spdlog::spdlog)
