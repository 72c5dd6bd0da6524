#include "react/can/event.hpp"

#include <algorithm>
#include <cstdio>

namespace react::can {
namespace {

// Error classes and controller status bits of linux/can/error.h. Spelled out so this pure
// decoder builds on any host; socketcan_bus.cpp checks them against the kernel header, and the
// tests build their frames from the kernel header's names.
constexpr std::uint32_t kTxTimeout = 0x001;
constexpr std::uint32_t kLostArbitration = 0x002;
constexpr std::uint32_t kController = 0x004;
constexpr std::uint32_t kProtocol = 0x008;
constexpr std::uint32_t kTransceiver = 0x010;
constexpr std::uint32_t kNoAck = 0x020;
constexpr std::uint32_t kBusOff = 0x040;
constexpr std::uint32_t kBusError = 0x080;
constexpr std::uint32_t kRestarted = 0x100;
constexpr std::uint32_t kCounters = 0x200;
constexpr std::uint32_t kKnownClasses = 0x3FF;

constexpr std::uint8_t kCtrlRxOverflow = 0x01;
constexpr std::uint8_t kCtrlTxOverflow = 0x02;
constexpr std::uint8_t kCtrlWarning = 0x04 | 0x08;  // RX or TX warning
constexpr std::uint8_t kCtrlPassive = 0x10 | 0x20;  // RX or TX passive
constexpr std::uint8_t kCtrlActive = 0x40;

ErrorFrame controller_frame(std::uint8_t status, int tx_errors, int rx_errors) {
  ErrorFrame frame;
  frame.classes = kController;
  frame.data[1] = status;
  if (tx_errors >= 0 || rx_errors >= 0) {
    frame.classes |= kCounters;
    frame.data[6] = static_cast<std::uint8_t>(std::clamp(tx_errors, 0, 255));
    frame.data[7] = static_cast<std::uint8_t>(std::clamp(rx_errors, 0, 255));
  }
  return frame;
}

}  // namespace

ErrorFrame error_warning_frame(int tx_errors, int rx_errors) {
  return controller_frame(0x08, tx_errors, rx_errors);  // CAN_ERR_CRTL_TX_WARNING
}
ErrorFrame error_passive_frame(int tx_errors, int rx_errors) {
  return controller_frame(0x20, tx_errors, rx_errors);  // CAN_ERR_CRTL_TX_PASSIVE
}
ErrorFrame error_active_frame(int tx_errors, int rx_errors) {
  return controller_frame(kCtrlActive, tx_errors, rx_errors);
}
ErrorFrame bus_off_frame() {
  ErrorFrame frame;
  frame.classes = kBusOff;
  return frame;
}
ErrorFrame restarted_frame() {
  ErrorFrame frame;
  frame.classes = kRestarted;
  return frame;
}

std::vector<BusEvent> decode_error_frame(const ErrorFrame& frame, BusState state, TimeNs stamp) {
  return decode_error_frame(frame.classes, frame.data, state, stamp);
}

std::string_view to_string(BusState state) {
  switch (state) {
    case BusState::kErrorActive:
      return "error-active";
    case BusState::kErrorWarning:
      return "error-warning";
    case BusState::kErrorPassive:
      return "error-passive";
    case BusState::kBusOff:
      return "bus-off";
    case BusState::kDown:
      return "down";
  }
  return "unknown";
}

std::string_view to_string(EventKind kind) {
  switch (kind) {
    case EventKind::kInterfaceDown:
      return "interface down";
    case EventKind::kInterfaceUp:
      return "interface up";
    case EventKind::kErrorWarning:
      return "error warning";
    case EventKind::kErrorPassive:
      return "error passive";
    case EventKind::kErrorActive:
      return "error active";
    case EventKind::kBusOff:
      return "bus-off";
    case EventKind::kRestarted:
      return "controller restarted";
    case EventKind::kTxTimeout:
      return "tx timeout";
    case EventKind::kArbitrationLost:
      return "arbitration lost";
    case EventKind::kNoAck:
      return "no ack";
    case EventKind::kProtocolViolation:
      return "protocol violation";
    case EventKind::kTransceiverError:
      return "transceiver error";
    case EventKind::kControllerOverflow:
      return "controller buffer overflow";
    case EventKind::kBusError:
      return "bus error";
    case EventKind::kFramesDropped:
      return "frames dropped";
  }
  return "unknown";
}

std::string describe(const BusEvent& event) {
  std::string text(to_string(event.kind));
  char buffer[96];
  switch (event.kind) {
    case EventKind::kFramesDropped:
      text += " (" + std::to_string(event.dropped) + ")";
      break;
    case EventKind::kArbitrationLost:
      if (event.error_data[0] != 0) text += " at bit " + std::to_string(event.error_data[0]);
      break;
    case EventKind::kProtocolViolation:
      std::snprintf(buffer, sizeof buffer, " (type 0x%02X, location 0x%02X)", event.error_data[2],
                    event.error_data[3]);
      text += buffer;
      break;
    case EventKind::kTransceiverError:
      std::snprintf(buffer, sizeof buffer, " (status 0x%02X)", event.error_data[4]);
      text += buffer;
      break;
    case EventKind::kControllerOverflow:
      text += (event.error_data[1] & kCtrlRxOverflow) != 0 ? " (rx)" : " (tx)";
      break;
    case EventKind::kBusError:
      if ((event.error_classes & ~kKnownClasses) != 0) {
        std::snprintf(buffer, sizeof buffer, " (unknown error classes 0x%X)",
                      event.error_classes & ~kKnownClasses);
        text += buffer;
      }
      break;
    default:
      break;
  }
  if (event.tx_error_count >= 0) {
    text += " (tx errors " + std::to_string(event.tx_error_count) + ", rx errors " +
            std::to_string(event.rx_error_count) + ")";
  }
  return text;
}

std::vector<BusEvent> decode_error_frame(std::uint32_t error_classes,
                                         const std::array<std::uint8_t, 8>& data, BusState state,
                                         TimeNs stamp) {
  std::vector<BusEvent> events;
  auto add = [&](EventKind kind, BusState after) {
    BusEvent event;
    event.kind = kind;
    event.state = after;
    event.stamp = stamp;
    event.error_classes = error_classes;
    event.error_data = data;
    // The counters are only meaningful when the driver says it filled them in (CAN_ERR_CNT).
    if ((error_classes & kCounters) != 0) {
      event.tx_error_count = data[6];
      event.rx_error_count = data[7];
    }
    events.push_back(event);
    state = after;
  };

  if ((error_classes & kTxTimeout) != 0) add(EventKind::kTxTimeout, state);
  if ((error_classes & kLostArbitration) != 0) add(EventKind::kArbitrationLost, state);
  if ((error_classes & kController) != 0) {
    const std::uint8_t status = data[1];
    if ((status & (kCtrlRxOverflow | kCtrlTxOverflow)) != 0) {
      add(EventKind::kControllerOverflow, state);
    }
    // The kernel (can_change_state) sets the bits of the state reached, for whichever counter
    // (rx, tx) got there; passive outranks warning when both appear.
    if ((status & kCtrlPassive) != 0) {
      add(EventKind::kErrorPassive, BusState::kErrorPassive);
    } else if ((status & kCtrlWarning) != 0) {
      add(EventKind::kErrorWarning, BusState::kErrorWarning);
    } else if ((status & kCtrlActive) != 0) {
      add(EventKind::kErrorActive, BusState::kErrorActive);
    }
  }
  if ((error_classes & kProtocol) != 0) add(EventKind::kProtocolViolation, state);
  if ((error_classes & kTransceiver) != 0) add(EventKind::kTransceiverError, state);
  if ((error_classes & kNoAck) != 0) add(EventKind::kNoAck, state);
  if ((error_classes & kBusOff) != 0) add(EventKind::kBusOff, BusState::kBusOff);
  if ((error_classes & kBusError) != 0) add(EventKind::kBusError, state);
  if ((error_classes & kRestarted) != 0) add(EventKind::kRestarted, BusState::kErrorActive);
  // A frame with nothing this decoder knows (a newer kernel's class, or only CAN_ERR_CNT) still
  // says something went wrong: report it rather than dropping it.
  if (events.empty()) add(EventKind::kBusError, state);
  return events;
}

}  // namespace react::can
