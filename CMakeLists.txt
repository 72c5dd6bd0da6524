cmake_minimum_required(VERSION 3.25)
project(react_fleet VERSION 0.1.0 DESCRIPTION "REACT formation navigation for Ackermann robot fleets"
        LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# `cmake --install` and cpack package what is built and do not build first (deploy/: the
# package test runs cpack while the other tests run).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

option(REACT_WERROR "Treat warnings in project code as errors" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(ReactTargets)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(GTest REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)
find_package(LEMON REQUIRED NAMES lemon)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(PkgConfig REQUIRED)
# libsystemd's sd_notify: READY=1 and the watchdog of the systemd services (deploy/systemd).
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
find_program(FASTDDSGEN fastddsgen REQUIRED)
# Eclipse Cyclone DDS: the second DDS implementation of the interoperability tests (tests/interop).
find_package(CycloneDDS 0.10 REQUIRED)
find_program(CYCLONEDDS_IDLC idlc REQUIRED)

enable_testing()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(robot_agent)
add_subdirectory(manager)
add_subdirectory(sim_bridge)
add_subdirectory(tools)
add_subdirectory(tests)
add_subdirectory(deploy)
