#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "react/core/time.hpp"

// What happens to a bus besides frames: the interface going down and up, the controller's error
// state (error active / warning / passive, bus-off) and the error conditions SocketCAN reports as
// error frames (linux/can/error.h). A CanBus hands them out through receive(), in order with the
// frames, so a driver reacts to bus-off in the same loop that handles its frames.
namespace react::can {

// The bus state as far as this node can tell.
enum class BusState : std::uint8_t {
  kErrorActive,   // normal operation (the UDP bus's state until an error frame is injected)
  kErrorWarning,  // an error counter reached 96
  kErrorPassive,  // an error counter exceeded 127: this node may no longer signal errors
  kBusOff,        // transmit error counter exceeded 255: the controller is off the bus until it
                  //   is restarted (restart-ms or `ip link set ... type can restart`)
  kDown,          // the interface is down or gone; the bus waits for it and reconnects
};

enum class EventKind : std::uint8_t {
  kInterfaceDown,       // the interface went down or vanished (state kDown)
  kInterfaceUp,         // it is back and the bus delivers frames again (state kErrorActive)
  kErrorWarning,        // controller reached error warning (state kErrorWarning)
  kErrorPassive,        // controller reached error passive (state kErrorPassive)
  kErrorActive,         // controller recovered to error active (state kErrorActive)
  kBusOff,              // controller went bus-off (state kBusOff)
  kRestarted,           // controller restarted after bus-off (state kErrorActive)
  kTxTimeout,           // the driver timed out a transmission
  kArbitrationLost,     // lost arbitration (bit position in error_data[0], 0 = unknown)
  kNoAck,               // a transmitted frame got no ACK (no other node on the bus?)
  kProtocolViolation,   // bit/form/stuff error... (type error_data[2], location error_data[3])
  kTransceiverError,    // wiring problem (CAN_ERR_TRX_* in error_data[4])
  kControllerOverflow,  // the controller's RX or TX buffer overflowed (error_data[1])
  kBusError,            // a bus error without further detail, or an unknown error class
  kFramesDropped,       // the receive queue overflowed: `dropped` frames were lost
};

std::string_view to_string(BusState state);
std::string_view to_string(EventKind kind);

struct BusEvent {
  EventKind kind = EventKind::kBusError;
  BusState state = BusState::kErrorActive;  // the bus state after this event
  TimeNs stamp = 0;                         // when it was observed (system clock ns)
  // From an error frame: its error classes (CAN_ERR_* bits of the identifier, flag removed) and
  // data; zero otherwise.
  std::uint32_t error_classes = 0;
  std::array<std::uint8_t, 8> error_data{};
  int tx_error_count = -1;    // controller's TX/RX error counters when the frame carried them
  int rx_error_count = -1;    //   (CAN_ERR_CNT), -1 otherwise
  std::uint64_t dropped = 0;  // kFramesDropped: frames lost since the previous such event

  bool operator==(const BusEvent&) const = default;
};

// One line for logs: "bus-off (tx errors 248, rx errors 0)", "interface down", ...
std::string describe(const BusEvent& event);

// A SocketCAN error frame: what the kernel (or, on the UDP bus, a simulator through
// CanBus::inject_error) reports about the controller. `classes` are the CAN_ERR_* bits of the
// identifier without CAN_ERR_FLAG (<= 0x1FFFFFFF), `data` the 8 data bytes laid out as in
// linux/can/error.h (data[1] controller status, data[6] / data[7] TX / RX error counters, ...).
struct ErrorFrame {
  std::uint32_t classes = 0;
  std::array<std::uint8_t, 8> data{};

  bool operator==(const ErrorFrame&) const = default;
};

// Error frames as a controller driver sends them (drivers/net/can/dev), for simulators and
// tests: each decodes (decode_error_frame) into the event its name says. With counters >= 0
// they also carry CAN_ERR_CNT and the counters (clamped to 0..255).
ErrorFrame error_warning_frame(int tx_errors = -1, int rx_errors = -1);  // kErrorWarning (TX)
ErrorFrame error_passive_frame(int tx_errors = -1, int rx_errors = -1);  // kErrorPassive (TX)
ErrorFrame error_active_frame(int tx_errors = -1, int rx_errors = -1);   // kErrorActive
ErrorFrame bus_off_frame();                                              // kBusOff
ErrorFrame restarted_frame();                                            // kRestarted

// Decodes one SocketCAN error frame (its identifier without CAN_ERR_FLAG, and its 8 data bytes)
// into events, in the order the classes are listed in linux/can/error.h; `state` is the bus state
// before the frame, each event carries the state after it. Pure: tests feed it constructed
// frames. Unknown classes give one kBusError event; it never fails.
std::vector<BusEvent> decode_error_frame(std::uint32_t error_classes,
                                         const std::array<std::uint8_t, 8>& data, BusState state,
                                         TimeNs stamp);
// The same for an ErrorFrame.
std::vector<BusEvent> decode_error_frame(const ErrorFrame& frame, BusState state, TimeNs stamp);

}  // namespace react::can
