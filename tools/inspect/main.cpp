// react_inspect: list, echo and measure the fleet's DDS topics (docs/messages.md).
//   react_inspect list [--duration S]
//   react_inspect echo TOPIC [--count N] [--key ROBOT_ID] [--json]
//   react_inspect hz TOPIC [--window S] [--duration S]
// Exit codes: 0 ok, 1 runtime failure, 2 usage or configuration error.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <optional>

#include "react/app/process.hpp"
#include "react/dds/participant.hpp"
#include "react/inspect/commands.hpp"
#include "react/inspect/session.hpp"
#include "react/inspect/topics.hpp"

namespace {

constexpr const char* kProcess = "react_inspect";

// At least 1 ms: a positive duration must not round to "no time at all".
std::chrono::milliseconds milliseconds(double seconds) {
  return std::chrono::milliseconds(std::max<std::int64_t>(1, std::llround(seconds * 1e3)));
}

}  // namespace

int main(int argc, char** argv) {
  // First, before any thread exists (DDS's inherit the signal mask).
  react::app::ShutdownSignal shutdown;
  react::inspect::log_to_stderr();

  CLI::App app{
      "react_inspect: list the REACT fleet's DDS topics, print their samples, measure "
      "their rates"};
  react::app::CommonOptions common;
  common.log_level = "warn";  // a tool's stdout is its output; only problems go to stderr
  react::app::add_common_options(app, common);
  std::optional<int> domain;
  app.add_option("--domain", domain,
                 "DDS domain id, overrides react.yaml's dds.domain_id and REACT_DOMAIN_ID")
      ->check(CLI::Range(0, 232));
  app.require_subcommand(1);
  // Common options may follow the subcommand: `react_inspect echo TOPIC --domain 3`.
  app.fallthrough();
  app.footer("Topics: " + react::inspect::topic_names() +
             "\nWithout --config, if the default react.yaml is missing, Fast DDS defaults are "
             "used.\nCommon options (--config, --log-level, --domain) may also follow the "
             "subcommand.\nExit codes: 0 ok, 1 runtime failure, 2 usage or configuration error.");

  double list_duration_s = 2.0;
  CLI::App* list = app.add_subcommand(
      "list",
      "discover the DDS graph and print every topic (react and foreign) with its type, "
      "writers, readers and their participants");
  list->add_option("--duration", list_duration_s, "seconds to listen to discovery")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();

  react::inspect::EchoOptions echo_options;
  CLI::App* echo = app.add_subcommand(
      "echo",
      "print each valid sample of a react topic, one per line; rejected samples are "
      "counted per reason on stderr at the end");
  echo->add_option("TOPIC", echo_options.topic, "react topic name, e.g. react/robot_state")
      ->required();
  echo->add_option("--count", echo_options.count, "stop after N samples (default: at SIGINT)")
      ->check(CLI::PositiveNumber);
  echo->add_option("--key", echo_options.key, "only samples of this robot id (keyed topics)");
  echo->add_flag("--json", echo_options.json, "one JSON object per line");

  react::inspect::HzOptions hz_options;
  double window_s = 1.0;
  std::optional<double> hz_duration_s;
  CLI::App* hz = app.add_subcommand(
      "hz",
      "print the rate of a react topic every window, per robot and overall, with the "
      "min/max/mean period");
  hz->add_option("TOPIC", hz_options.topic, "react topic name, e.g. react/trajectory")->required();
  hz->add_option("--window", window_s, "seconds per report")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  hz->add_option("--duration", hz_duration_s, "exit after this many seconds (default: SIGINT)")
      ->check(CLI::PositiveNumber);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? react::inspect::kExitOk : react::inspect::kExitUsage;
  }

  const std::string& topic = *echo ? echo_options.topic : hz_options.topic;
  if (*echo || *hz) {
    if (auto problem = react::inspect::check_topic(topic, *echo && echo_options.key)) {
      std::cerr << kProcess << ": " << *problem << "\n";
      return react::inspect::kExitUsage;
    }
  }
  const bool config_given = app.get_option("--config")->count() > 0;
  std::optional<react::inspect::Session> session =
      react::inspect::open_session(kProcess, common, config_given, domain, std::cerr);
  if (!session) return react::inspect::kExitUsage;
  if (echo_options.key && !session->roster.contains(*echo_options.key)) {
    std::cerr << kProcess << ": note: robot " << *echo_options.key
              << " is not in the fleet; its samples are rejected\n";
  }

  const react::inspect::StopRequested stop = [&](std::chrono::milliseconds timeout) {
    return shutdown.wait(timeout);
  };
  try {
    if (*list) {
      react::inspect::ListOptions options;
      options.duration = milliseconds(list_duration_s);
      return react::inspect::run_list(session->participant, options, stop, std::cout, std::cerr);
    }
    react::dds::Participant participant(session->participant);
    if (*echo) {
      echo_options.roster = session->roster;
      return react::inspect::run_echo(participant, echo_options, stop, std::cout, std::cerr);
    }
    hz_options.roster = session->roster;
    hz_options.window = milliseconds(window_s);
    if (hz_duration_s) hz_options.duration = milliseconds(*hz_duration_s);
    return react::inspect::run_hz(participant, hz_options, stop, std::cout, std::cerr);
  } catch (const react::dds::DdsError& e) {
    std::cerr << kProcess << ": " << e.what() << "\n";
    return react::inspect::kExitFailure;
  }
}
