// react_bench: benchmarks of the REACT fleet algorithms. Prints tables, or JSON with --json.
//
//   react_bench assignment [--sizes 8,16,...] [--repeat 20] [--json] [--dump FILE]
//   react_bench jstp [--robots 7] [--cycles 200] [--spatial] [--json]
//   react_bench system [--robots 7,15,30] [--seconds 30] [--warmup 5] [--json] [--bin DIR]
//                      [--config FILE] [--keep DIR]

#include <CLI/CLI.hpp>
#include <iostream>

#include "assignment_bench.hpp"
#include "jstp_bench.hpp"
#include "react/core/version.hpp"
#include "react/log/logging.hpp"
#include "system_bench.hpp"

int main(int argc, char** argv) {
  CLI::App app{"react_bench: benchmarks of the REACT fleet algorithms"};
  app.set_version_flag("--version", std::string("react_bench ") + react::kVersion);
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  react::bench::SystemBenchOptions system;
  app.add_option("--config", system.config_file,
                 "react.yaml: the vehicle, planner and DDS profile of the system benchmark's "
                 "runs (default " +
                     (react::bench::default_bench_config_dir() / "react.yaml").string() + ")");
  app.require_subcommand(1);
  app.fallthrough();  // the common options may follow the subcommand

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

  CLI::App* system_cmd = app.add_subcommand(
      "system",
      "the multi-process simulation (react_sim_bridge, react_manager, N react_agent over Fast "
      "DDS): CPU and memory per process, missed planning cycles, react/trajectory latency");
  system_cmd->add_option("--robots", system.robots, "fleet sizes N (1..100), one run each")
      ->delimiter(',')
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  system_cmd->add_option("--seconds", system.seconds, "measurement window per run [s]")
      ->check(CLI::Range(1.0, 3600.0))
      ->capture_default_str();
  system_cmd
      ->add_option("--warmup", system.warmup,
                   "from every robot planning and the formation moving to the window [s]")
      ->check(CLI::Range(0.0, 600.0))
      ->capture_default_str();
  system_cmd->add_flag("--json", system.json, "print JSON instead of the table");
  system_cmd->add_option("--bin", system.bin_dir,
                         "directory of react_agent, react_manager, react_sim_bridge (default: "
                         "this executable's, " +
                             react::bench::default_bench_bin_dir().string() + ")");
  system_cmd->add_option("--keep", system.keep_dir,
                         "write the generated files and the processes' logs to DIR/n<N>/ and "
                         "keep them (default: a temporary directory, removed)");

  CLI11_PARSE(app, argc, argv);
  if (!react::log::configure(log_level, "react_bench")) return 2;
  if (*assignment_cmd) return react::bench::run_assignment_bench(assignment, std::cout);
  if (*jstp_cmd) return react::bench::run_jstp_bench(jstp, std::cout);
  if (*system_cmd) return react::bench::run_system_bench(system, std::cout);
  return 2;
}
