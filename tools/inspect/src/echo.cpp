#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <ostream>
#include <vector>

#include "react/dds/subscriber.hpp"
#include "react/inspect/commands.hpp"
#include "react/inspect/format.hpp"
#include "react/inspect/topics.hpp"

namespace react::inspect {
namespace {

using namespace std::chrono_literals;

// How often the printing loop looks for a stop request while no sample arrives.
constexpr auto kStopPollInterval = 100ms;

// Formatted lines from Fast DDS's listener thread to the main thread, which writes them. The
// listener must never block on a slow terminal or a paused pipe: past `capacity` lines are
// dropped and counted instead.
class LineQueue {
 public:
  explicit LineQueue(std::size_t capacity) : capacity_(capacity) {}

  void push(std::string line) {
    {
      std::lock_guard lock(mutex_);
      if (lines_.size() >= capacity_) {
        ++dropped_;
        return;
      }
      lines_.push_back(std::move(line));
    }
    ready_.notify_one();
  }

  // Moves every queued line into `out` (emptied first), waiting up to `timeout` for one.
  void pop_all(std::vector<std::string>& out, std::chrono::milliseconds timeout) {
    out.clear();
    std::unique_lock lock(mutex_);
    ready_.wait_for(lock, timeout, [&] { return !lines_.empty(); });
    out.assign(std::make_move_iterator(lines_.begin()), std::make_move_iterator(lines_.end()));
    lines_.clear();
  }

  std::uint64_t dropped() const {
    std::lock_guard lock(mutex_);
    return dropped_;
  }

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::string> lines_;
  std::uint64_t dropped_ = 0;
};

constexpr std::size_t kMaxQueuedLines = 10000;

template <class Sample>
std::string format_line(const Sample& sample, bool json) {
  return json ? dump_line(to_json(sample)) : to_text(sample);
}

template <class Topic>
int echo(dds::Participant& participant, const EchoOptions& options, const StopRequested& stop,
         std::ostream& out, std::ostream& err) {
  LineQueue queue(kMaxQueuedLines);
  // Samples handed to the queue; with --count, no more than that many are formatted.
  std::atomic<std::uint64_t> taken{0};
  typename dds::Subscriber<Topic>::Options subscriber_options;
  subscriber_options.roster = options.roster;
  subscriber_options.on_sample = [&](const typename Topic::Sample& sample) {
    if (options.key && Topic::key(sample) != *options.key) return;
    if (options.count && taken.fetch_add(1) >= *options.count) return;
    queue.push(format_line(sample, options.json));
  };
  // Declared after what its callback uses, so it is destroyed (and quiet) before them.
  dds::Subscriber<Topic> subscriber(participant, subscriber_options);

  std::uint64_t printed = 0;
  std::vector<std::string> lines;
  bool output_failed = false;
  while (!(options.count && printed >= *options.count) && !output_failed) {
    if (stop(0ms)) break;
    queue.pop_all(lines, kStopPollInterval);
    for (const std::string& line : lines) out << line << '\n';
    // Flushed per batch: a pipe (a test, jq, grep) sees each sample when it arrives.
    out.flush();
    printed += lines.size();
    output_failed = !out;
  }
  err << "react_inspect: "
      << format_statistics(Topic::kName, subscriber.statistics(), printed, queue.dropped()) << '\n';
  if (output_failed) {
    err << "react_inspect: cannot write to standard output\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

int run_echo(dds::Participant& participant, const EchoOptions& options, const StopRequested& stop,
             std::ostream& out, std::ostream& err) {
  int code = kExitUsage;
  visit_topic(options.topic,
              [&]<class Topic>() { code = echo<Topic>(participant, options, stop, out, err); });
  return code;
}

}  // namespace react::inspect
