// react_bench: benchmarks of the REACT fleet algorithms. Prints tables, or JSON with --json.
//
//   react_bench assignment [--sizes 8,16,...] [--repeat 20] [--json] [--dump FILE]
//   react_bench jstp [--robots 7] [--cycles 200] [--spatial] [--json]

#include <CLI/CLI.hpp>
#include <iostream>

#include "assignment_bench.hpp"
#include "jstp_bench.hpp"
#include "react/core/version.hpp"
#include "react/log/logging.hpp"

int main(int argc, char** argv) {
  CLI::App app{"react_bench: benchmarks of the REACT fleet algorithms"};
  app.set_version_flag("--version", std::string("react_bench ") + react::kVersion);
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.require_subcommand(1);

  react::bench::AssignmentBenchOptions assignment;
  CLI::App* assignment_cmd =
      app.add_subcommand("assignment",
                         "TCF-R2T vs the Hungarian-based baseline on the paper's Table I scenario "
                         "(interlaced 4 -> 2 columns)");
  assignment_cmd->add_option("--sizes", assignment.sizes, "formation sizes N (1..200)")
      ->delimiter(',')
      ->check(CLI::Range(1, 200))
      ->capture_default_str();
  assignment_cmd->add_option("--repeat", assignment.repeat, "timed runs per size")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  assignment_cmd->add_flag("--json", assignment.json, "print JSON instead of the table");
  assignment_cmd->add_option("--dump", assignment.dump_file,
                             "write every instance and both solutions as JSON to this file");
  assignment_cmd
      ->add_option("--hungarian-cap", assignment.hungarian_cap,
                   "most assignments the baseline tries")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();

  react::bench::JstpBenchOptions jstp;
  CLI::App* jstp_cmd = app.add_subcommand(
      "jstp",
      "20 Hz JSTP replanning of an interlaced formation past two obstacles (paper Sec. V-B)");
  jstp_cmd->add_option("--robots", jstp.robots, "formation size N (1..64)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  jstp_cmd->add_option("--cycles", jstp.cycles, "20 Hz planning cycles")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  jstp_cmd->add_flag("--spatial", jstp.spatial, "JSTP-Spatial: durations fixed");
  jstp_cmd->add_flag("--json", jstp.json, "print JSON instead of the table");

  CLI11_PARSE(app, argc, argv);
  if (!react::log::configure(log_level, "react_bench")) return 2;
  if (*assignment_cmd) return react::bench::run_assignment_bench(assignment, std::cout);
  if (*jstp_cmd) return react::bench::run_jstp_bench(jstp, std::cout);
  return 2;
}
