#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "react/canopen/sdo.hpp"
#include "react/core/time.hpp"

// The client end of one SDO channel (CiA 301 7.2.4): one expedited transfer at a time with one
// server, a response timeout, and retries. Pure and time-driven: it returns the frames to send
// instead of sending them, and finished transfers instead of calling back.
namespace react::canopen {

struct SdoClientOptions {
  // How long to wait for the server's response to one request; default 100 ms.
  TimeNs timeout = 100'000'000;
  // How many times a request that timed out is sent again before the transfer fails; default 2.
  // An expedited transfer is idempotent, so a repeated request is harmless.
  int retries = 2;
};

// How a transfer ended.
struct SdoResult {
  SdoRequest request;
  bool ok = false;
  SdoData data;                  // an upload's value (as many bytes as the server sent)
  std::uint32_t abort_code = 0;  // when !ok: the server's abort code, or the one we sent
  bool aborted_by_server = false;
  std::string error;  // when !ok: "SDO read 0x6061:00 from node 1: ..."
  int attempts = 0;   // requests sent
};

// What the caller must do after a call: send a frame, and/or take a finished transfer.
struct SdoStep {
  std::optional<can::CanFrame> send;
  std::optional<SdoResult> done;
};

class SdoClient {
 public:
  SdoClient(NodeId server, SdoClientOptions options);

  NodeId server() const { return server_; }
  bool busy() const { return active_.has_value(); }

  // Starts a transfer (request.node must be the server). For an upload, `expected_size` is the
  // object's size in bytes (1..4): a response of another size fails the transfer with abort
  // 0x06070010; 0 accepts any size. Returns the request frame to send, or an error if a
  // transfer is already running or the request cannot be encoded.
  Result<can::CanFrame> start(const SdoRequest& request, std::uint8_t expected_size, TimeNs now);

  // A frame from 0x580 + server while a transfer runs. A response that answers it ends the
  // transfer; a malformed one, or one about another object, fails it (and an abort goes back to
  // the server: 0x05040001 for a bad command specifier, 0x08000000 otherwise). Frames while
  // idle are ignored (late answers to a transfer that timed out).
  SdoStep on_frame(const can::CanFrame& frame, TimeNs now);

  // Checks the timeout: sends the request again while retries remain, then fails the transfer
  // and sends abort 0x05040000 (SDO protocol timed out).
  SdoStep update(TimeNs now);

  // Drops the running transfer without a word to the server (the node was reset).
  void cancel() { active_.reset(); }

  // Frames received while idle (ignored).
  std::uint64_t ignored_frames() const { return ignored_frames_; }

 private:
  struct Active {
    SdoRequest request;
    can::CanFrame frame;
    std::uint8_t expected_size = 0;
    TimeNs deadline = 0;
    int attempts = 0;
  };

  SdoStep fail(std::uint32_t abort_code, bool by_server, const std::string& why, bool send_abort);

  NodeId server_;
  SdoClientOptions options_;
  std::optional<Active> active_;
  std::uint64_t ignored_frames_ = 0;
};

// "SDO write 0x6060:00 to node 1" / "SDO read 0x6061:00 from node 1", for messages.
std::string describe(const SdoRequest& request);

}  // namespace react::canopen
