#include "react/canopen/sdo_client.hpp"

namespace react::canopen {

std::string describe(const SdoRequest& request) {
  const std::string node = std::to_string(request.node);
  switch (request.kind) {
    case SdoRequest::Kind::kDownload:
      return "SDO write " + to_string(request.address) + " to node " + node;
    case SdoRequest::Kind::kUpload:
      return "SDO read " + to_string(request.address) + " from node " + node;
    case SdoRequest::Kind::kAbort:
      return "SDO abort " + to_string(request.address) + " to node " + node;
  }
  return "SDO";
}

SdoClient::SdoClient(NodeId server, SdoClientOptions options)
    : server_(server), options_(options) {}

Result<can::CanFrame> SdoClient::start(const SdoRequest& request, std::uint8_t expected_size,
                                       TimeNs now) {
  if (active_) {
    return react::Error{describe(request) + ": the SDO channel is busy with " +
                        describe(active_->request)};
  }
  if (request.node != server_) {
    return react::Error{describe(request) + ": this client talks to node " +
                        std::to_string(server_)};
  }
  if (request.kind == SdoRequest::Kind::kAbort) {
    return react::Error{describe(request) + ": an abort is not a transfer"};
  }
  if (expected_size > 4) {
    return react::Error{describe(request) + ": expected size " + std::to_string(expected_size) +
                        " exceeds 4 bytes (expedited)"};
  }
  auto frame = encode(request);
  if (!frame) return react::Error{describe(request) + ": " + frame.error().message};
  Active active;
  active.request = request;
  active.frame = *frame;
  active.expected_size = expected_size;
  active.deadline = now + options_.timeout;
  active.attempts = 1;
  active_ = active;
  return *frame;
}

SdoStep SdoClient::fail(std::uint32_t abort_code, bool by_server, const std::string& why,
                        bool send_abort) {
  SdoStep step;
  SdoResult result;
  result.request = active_->request;
  result.ok = false;
  result.abort_code = abort_code;
  result.aborted_by_server = by_server;
  result.error = describe(active_->request) + ": " + why;
  result.attempts = active_->attempts;
  if (send_abort) {
    auto frame = encode(SdoRequest::abort(server_, active_->request.address, abort_code));
    if (frame) step.send = *frame;
  }
  step.done = std::move(result);
  active_.reset();
  return step;
}

SdoStep SdoClient::on_frame(const can::CanFrame& frame, TimeNs /*now*/) {
  if (!active_) {
    ++ignored_frames_;
    return {};
  }
  auto response = decode_sdo_response(frame);
  if (!response) {
    return fail(kAbortCommandSpecifier, false, "malformed response: " + response.error().message,
                true);
  }
  if (response->node != server_) {
    ++ignored_frames_;  // another server's channel: not ours to judge
    return {};
  }
  const SdoRequest& request = active_->request;
  if (response->address != request.address) {
    return fail(
        kAbortGeneral, false,
        "response is about " + to_string(response->address) + ", not " + to_string(request.address),
        true);
  }
  if (response->kind == SdoResponse::Kind::kAbort) {
    return fail(response->abort_code, true,
                "aborted by the server: " + abort_text(response->abort_code), false);
  }
  const bool upload = request.kind == SdoRequest::Kind::kUpload;
  if (upload != (response->kind == SdoResponse::Kind::kUploaded)) {
    return fail(kAbortCommandSpecifier, false,
                upload ? "answered with a download response" : "answered with an upload response",
                true);
  }
  if (upload && active_->expected_size != 0 && response->size_indicated &&
      response->data.size != active_->expected_size) {
    return fail(kAbortLengthMismatch, false,
                "response has " + std::to_string(response->data.size) + " bytes, the object " +
                    std::to_string(active_->expected_size),
                true);
  }
  SdoStep step;
  SdoResult result;
  result.request = request;
  result.ok = true;
  result.data = response->data;
  if (upload && !response->size_indicated && active_->expected_size != 0) {
    result.data.size = active_->expected_size;  // size not indicated: the object's own
  }
  result.attempts = active_->attempts;
  step.done = std::move(result);
  active_.reset();
  return step;
}

SdoStep SdoClient::update(TimeNs now) {
  if (!active_ || now < active_->deadline) return {};
  if (active_->attempts <= options_.retries) {
    ++active_->attempts;
    active_->deadline = now + options_.timeout;
    SdoStep step;
    step.send = active_->frame;
    return step;
  }
  return fail(kAbortTimeout, false,
              "no response within " + std::to_string(options_.timeout / 1'000'000) + " ms (" +
                  std::to_string(active_->attempts) + " attempts)",
              true);
}

}  // namespace react::canopen
