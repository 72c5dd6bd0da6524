#include "react/can/bus.hpp"

#include "posix.hpp"
#include "react/can/candump.hpp"
#include "react/can/config.hpp"
#include "react/can/udp_wire.hpp"

namespace react::can {

std::string_view to_string(BusKind kind) {
  switch (kind) {
    case BusKind::kSocketCan:
      return "socketcan";
    case BusKind::kUdp:
      return "udp";
  }
  return "unknown";
}

Result<bool> CanBus::send_batch(std::span<const CanFrame> frames) {
  if (auto valid = validate_batch(frames); !valid) return valid.error();
  for (const CanFrame& frame : frames) {
    if (auto sent = send(frame); !sent) return sent.error();
  }
  return true;
}

std::uint16_t default_udp_port(std::string_view bus_name) {
  return static_cast<std::uint16_t>(kUdpPortBase + bus_hash(bus_name) % kUdpPortCount);
}

Result<std::unique_ptr<CanBus>> open_bus(const BusOptions& options) {
  if (options.kind != BusKind::kSocketCan && options.kind != BusKind::kUdp) {
    return Error{ErrorCode::kInvalidArgument,
                 "CAN bus: unknown kind " + std::to_string(static_cast<int>(options.kind))};
  }
  if (auto valid = detail::validate_interface_name(options.kind, options.interface); !valid) {
    return valid.error();
  }
  if (auto valid = validate_filters(options.filters); !valid) {
    Error error = valid.error();
    error.message = std::string(to_string(options.kind)) + " CAN bus '" + options.interface +
                    "': " + error.message;
    return error;
  }
  std::unique_ptr<CandumpLogger> logger;
  if (!options.log_file.empty()) {
    auto opened = CandumpLogger::open(options.log_file, options.log_options);
    if (!opened) return opened.error();
    logger = std::move(opened.value());
  }
  return options.kind == BusKind::kSocketCan ? detail::open_socketcan(options, std::move(logger))
                                             : detail::open_udp(options, std::move(logger));
}

BusOptions bus_options(const config::CanConfig& config) {
  BusOptions options;
  options.kind = config.bus == config::CanBusKind::kUdp ? BusKind::kUdp : BusKind::kSocketCan;
  options.interface = config.interface;
  if (config.udp_address) {
    options.udp.address = *config.udp_address;
    options.udp.allow_non_loopback = true;  // the fleet file asked for it by name
  }
  return options;
}

BusOptions bus_options(const config::CanConfig& config, std::string_view log_file) {
  BusOptions options = bus_options(config);
  options.log_file = std::string(log_file);
  return options;
}

}  // namespace react::can
