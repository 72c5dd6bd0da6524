# react_app: what every executable's main() shares: the common flags (--config, --log-level,
# --version; CLI11 adds --help), loading react.yaml, the DDS participant it configures, and
# SIGINT/SIGTERM as a clean shutdown request, and the systemd notifications of a Type=notify
# service (service.hpp, libsystemd's sd_notify).
react_library(react_app
  SOURCES src/process.cpp src/service.cpp
  DEPS react_core react_config react_dds react_log CLI11::CLI11
  PRIVATE_DEPS PkgConfig::SYSTEMD)
