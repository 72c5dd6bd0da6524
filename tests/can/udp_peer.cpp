// The other process of the UDP bus multi-process tests.
//
//   react_can_udp_peer --bus NAME [--filter ID:MASK]...
//
// Opens the UDP bus NAME (with the filters, hex, standard frames only when given), prints
// "ready", then answers every frame with a copy whose identifier has bit 0x400 set (standard)
// or 0x10000000 (extended). A frame with identifier 0x7FF ends it: it prints
// "received N malformed M" (frames received before, datagrams rejected) and exits 0. Exits 2
// on bad arguments or when nothing ends it within 120 s.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "react/can/bus.hpp"

using namespace react::can;

int main(int argc, char** argv) {
  BusOptions options;
  options.kind = BusKind::kUdp;
  std::vector<CanFilter> filters;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--bus" && i + 1 < argc) {
      options.interface = argv[++i];
    } else if (arg == "--filter" && i + 1 < argc) {
      const std::string spec = argv[++i];
      const auto colon = spec.find(':');
      if (colon == std::string::npos) return 2;
      CanFilter filter;
      filter.id = static_cast<std::uint32_t>(std::stoul(spec.substr(0, colon), nullptr, 16));
      filter.mask = static_cast<std::uint32_t>(std::stoul(spec.substr(colon + 1), nullptr, 16));
      filter.format = FilterFormat::kStandard;
      filters.push_back(filter);
    } else {
      std::fprintf(stderr, "usage: react_can_udp_peer --bus NAME [--filter ID:MASK]...\n");
      return 2;
    }
  }
  if (!filters.empty()) {
    filters.push_back(CanFilter::exact(0x7FF));  // always hear the end
    options.filters = filters;
  }
  auto opened = open_bus(options);
  if (!opened.ok()) {
    std::fprintf(stderr, "react_can_udp_peer: %s\n", opened.error().message.c_str());
    return 2;
  }
  CanBus& bus = *opened.value();
  std::printf("ready\n");
  std::fflush(stdout);

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  std::uint64_t received = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    Received item = bus.receive(std::chrono::milliseconds(100));
    const CanFrame* frame = item.frame();
    if (frame == nullptr) continue;
    if (!frame->extended() && frame->id == 0x7FF) {
      std::printf("received %llu malformed %llu\n", static_cast<unsigned long long>(received),
                  static_cast<unsigned long long>(bus.stats().malformed));
      std::fflush(stdout);
      return 0;
    }
    ++received;
    CanFrame answer = *frame;
    answer.id |= frame->extended() ? 0x10000000U : 0x400U;
    while (true) {
      auto sent = bus.send(answer);
      if (sent.ok()) break;
      if (sent.error().code != ErrorCode::kBufferFull) {
        std::fprintf(stderr, "react_can_udp_peer: %s\n", sent.error().message.c_str());
        return 1;
      }
    }
  }
  return 2;
}
