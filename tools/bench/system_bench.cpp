#include "system_bench.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "react/app/process.hpp"
#include "react/config/error.hpp"
#include "react/config/scenario.hpp"
#include "react/config/system.hpp"
#include "react/core/statistics.hpp"
#include "react/dds/participant.hpp"
#include "react/dds/subscriber.hpp"

namespace react::bench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using SteadyClock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// The generated scenario: the formation's route along +x from the origin, the robots in a grid
// behind it (columns kLateral apart, rows kLongitudinal apart, the front row kFrontGap behind
// the route's start), all facing +x.
constexpr double kRouteSpeed = 0.3;    // [m/s]
constexpr double kLateral = 0.6;       // [m]
constexpr double kLongitudinal = 0.5;  // [m]
constexpr double kFrontGap = 0.5;      // [m]
constexpr int kColumns = 3;
// The scenario's duration (and the sim_bridge's --max-duration) beyond warm-up + window: the
// run must not end before the window does, even after a slow start. The bench stops it anyway.
constexpr double kScenarioMargin = 60.0;  // [s]

constexpr auto kPoll = 50ms;           // how often the bench looks at its children and samples
constexpr auto kTail = 1s;             // after the window, for the trajectories that close it
constexpr auto kStopTimeout = 10s;     // SIGTERM, then SIGKILL after this
constexpr double kStallSeconds = 1.0;  // no trajectory this long at the window's end: stalled

const char* const kChildLogLevel = "info";  // the processes' logs (their counters at shutdown)

double ms_between(TimeNs later, TimeNs earlier) {
  return static_cast<double>(later - earlier) * 1e-6;
}

double seconds_since(SteadyClock::time_point start) {
  return std::chrono::duration<double>(SteadyClock::now() - start).count();
}

// ---------------------------------------------------------------------------------------------
// Child processes: fork + exec (the child only makes async-signal-safe calls before exec), the
// child's stdout and stderr into files, SIGTERM to the child if the bench dies
// (PR_SET_PDEATHSIG: never a process left behind, even if the bench is killed), the signal
// mask cleared (the bench blocks SIGINT and SIGTERM to wait for them).

class Fd {
 public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  ~Fd() { reset(); }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_;
};

int open_or_throw(const fs::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(path.string() + ": " + std::strerror(errno));
  return fd;
}

class Child {
 public:
  // Starts argv[0] with `argv`; stdout to `out`, stderr to `err` (the same file if equal),
  // stdin from /dev/null. Throws std::runtime_error if it cannot be started.
  Child(std::string name, std::string kind, const std::vector<std::string>& argv,
        const fs::path& out, const fs::path& err)
      : name_(std::move(name)), kind_(std::move(kind)), log_(err) {
    std::vector<std::string> args = argv;
    std::vector<char*> arg_ptrs;
    for (std::string& a : args) arg_ptrs.push_back(a.data());
    arg_ptrs.push_back(nullptr);
    const Fd in(open_or_throw("/dev/null", O_RDONLY));
    const Fd out_fd(open_or_throw(out, O_WRONLY | O_CREAT | O_TRUNC));
    const Fd err_fd(err == out ? -1 : open_or_throw(err, O_WRONLY | O_CREAT | O_TRUNC));
    const int err_target = err == out ? out_fd.get() : err_fd.get();
    int pipe_fds[2];
    if (::pipe2(pipe_fds, O_CLOEXEC) != 0) {
      throw std::runtime_error(std::string("pipe2: ") + std::strerror(errno));
    }
    Fd read_end(pipe_fds[0]);
    Fd write_end(pipe_fds[1]);
    sigset_t none;
    sigemptyset(&none);
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::_exit(127);  // the bench is already gone
      ::sigprocmask(SIG_SETMASK, &none, nullptr);
      if (::dup2(in.get(), 0) < 0 || ::dup2(out_fd.get(), 1) < 0 || ::dup2(err_target, 2) < 0) {
        ::_exit(127);
      }
      ::execv(arg_ptrs[0], arg_ptrs.data());
      const int error = errno;
      if (::write(write_end.get(), &error, sizeof error) < 0) {
        // nothing left to report it with
      }
      ::_exit(127);
    }
    pid_ = pid;
    write_end.reset();
    int error = 0;
    ssize_t n = 0;
    do {
      n = ::read(read_end.get(), &error, sizeof error);
    } while (n < 0 && errno == EINTR);
    if (n == static_cast<ssize_t>(sizeof error)) {
      reap(true);
      throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(error));
    }
  }

  ~Child() {
    if (running_) {
      ::kill(pid_, SIGKILL);
      reap(true);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  const std::string& name() const { return name_; }
  const std::string& kind() const { return kind_; }
  const fs::path& log() const { return log_; }
  pid_t pid() const { return pid_; }

  // True while the child runs; reaps it once it has exited.
  bool running() {
    if (running_) reap(false);
    return running_;
  }

  void terminate() {
    if (!running()) return;
    ::kill(pid_, SIGTERM);
    terminated_ = SteadyClock::now();
    sent_term_ = true;
  }

  void kill_now() {
    if (!running()) return;
    ::kill(pid_, SIGKILL);
    killed_ = true;
    reap(true);
  }

  bool killed() const { return killed_; }
  // Seconds from SIGTERM to the exit (only after terminate() and an exit).
  std::optional<double> stop_seconds() const {
    if (!sent_term_ || running_) return std::nullopt;
    return std::chrono::duration<double>(exited_ - terminated_).count();
  }
  // "exit 0", "signal 9", "running".
  std::string exit_text() const {
    if (running_) return "running";
    if (WIFEXITED(status_)) return "exit " + std::to_string(WEXITSTATUS(status_));
    if (WIFSIGNALED(status_)) return "signal " + std::to_string(WTERMSIG(status_));
    return "status " + std::to_string(status_);
  }

 private:
  void reap(bool block) {
    int status = 0;
    pid_t r = 0;
    do {
      r = ::waitpid(pid_, &status, block ? 0 : WNOHANG);
    } while (r < 0 && errno == EINTR);
    if (r == pid_ || (r < 0 && errno == ECHILD)) {
      running_ = false;
      status_ = status;
      exited_ = SteadyClock::now();
    }
  }

  std::string name_;
  std::string kind_;  // sim_bridge, manager, agent
  fs::path log_;
  pid_t pid_ = -1;
  bool running_ = true;
  int status_ = 0;
  bool sent_term_ = false;
  bool killed_ = false;
  SteadyClock::time_point terminated_;
  SteadyClock::time_point exited_;
};

// Every process of one run; the destructor stops whatever still runs (errors, exceptions).
struct Children {
  std::vector<std::unique_ptr<Child>> all;

  ~Children() { stop(); }

  // SIGTERM to every running child, SIGKILL to those still running after kStopTimeout.
  void stop() {
    for (auto& c : all) c->terminate();
    const auto deadline = SteadyClock::now() + kStopTimeout;
    while (SteadyClock::now() < deadline &&
           std::any_of(all.begin(), all.end(), [](auto& c) { return c->running(); })) {
      std::this_thread::sleep_for(20ms);
    }
    for (auto& c : all) c->kill_now();
  }

  // The first child that is no longer running, if any.
  Child* dead() {
    for (auto& c : all) {
      if (!c->running()) return c.get();
    }
    return nullptr;
  }
};

std::string last_lines(const fs::path& file, std::size_t count) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::string out;
  for (std::size_t i = lines.size() > count ? lines.size() - count : 0; i < lines.size(); ++i) {
    out += "    " + lines[i] + "\n";
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// /proc

struct ProcSample {
  bool ok = false;
  double cpu_s = 0.0;  // utime + stime
  double rss_mib = 0.0;
  double hwm_mib = 0.0;
  int threads = 0;
};

// `pid` "self" for this process.
ProcSample read_proc(const std::string& pid) {
  ProcSample s;
  std::ifstream stat("/proc/" + pid + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return s;
  const std::size_t paren = line.rfind(')');  // the command name may hold spaces and ')'
  if (paren == std::string::npos) return s;
  std::istringstream rest(line.substr(paren + 1));
  std::vector<std::string> fields;  // fields[0] is field 3 (state) of proc(5)
  for (std::string f; rest >> f;) fields.push_back(f);
  if (fields.size() < 13) return s;
  try {
    const double ticks = std::stod(fields[11]) + std::stod(fields[12]);  // utime, stime
    s.cpu_s = ticks / static_cast<double>(::sysconf(_SC_CLK_TCK));
  } catch (const std::exception&) {
    return s;
  }
  std::ifstream status("/proc/" + pid + "/status");
  for (std::string l; std::getline(status, l);) {
    const auto value = [&](std::string_view key) -> std::optional<double> {
      if (l.rfind(key, 0) != 0) return std::nullopt;
      try {
        return std::stod(l.substr(key.size()));
      } catch (const std::exception&) {
        return std::nullopt;
      }
    };
    if (auto v = value("VmRSS:")) s.rss_mib = *v / 1024.0;
    if (auto v = value("VmHWM:")) s.hwm_mib = *v / 1024.0;
    if (auto v = value("Threads:")) s.threads = static_cast<int>(*v);
  }
  s.ok = true;
  return s;
}

// The whole machine: jiffies busy and in total, all CPUs (/proc/stat "cpu"), and the UDP
// datagrams the kernel dropped because a socket's receive buffer was full (/proc/net/snmp
// "Udp: RcvbufErrors"; -1 if unreadable).
struct MachineSample {
  double busy = 0.0;
  double total = 0.0;
  long long udp_receive_buffer_errors = -1;
};

// The value of column `name` in /proc/net/snmp's `protocol` rows (a header row of names, then
// a row of values), or -1.
long long read_snmp(const std::string& protocol, const std::string& name) {
  std::ifstream in("/proc/net/snmp");
  std::string header, values;
  const std::string prefix = protocol + ":";
  while (std::getline(in, header)) {
    if (header.rfind(prefix, 0) != 0 || !std::getline(in, values)) continue;
    std::istringstream names(header.substr(prefix.size())), numbers(values.substr(prefix.size()));
    std::string column;
    long long value = 0;
    while (names >> column && numbers >> value) {
      if (column == name) return value;
    }
    return -1;
  }
  return -1;
}

MachineSample read_machine() {
  std::ifstream in("/proc/stat");
  std::string label;
  in >> label;
  double v[8] = {};  // user nice system idle iowait irq softirq steal
  for (double& x : v) in >> x;
  MachineSample m;
  for (double x : v) m.total += x;
  m.busy = m.total - v[3] - v[4];
  m.udp_receive_buffer_errors = read_snmp("Udp", "RcvbufErrors");
  return m;
}

int usable_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1L, ::sysconf(_SC_NPROCESSORS_ONLN)));
}

std::vector<double> load_average() {
  std::ifstream in("/proc/loadavg");
  std::vector<double> out(3, 0.0);
  for (double& x : out) in >> x;
  return out;
}

// ---------------------------------------------------------------------------------------------
// What the bench hears on DDS (listener threads append; analysed after the run).

struct TrajectoryRecord {
  RobotId robot = 0;
  std::uint64_t seq = 0;
  TimeNs stamp = 0;     // the agent's planning cycle start (PlannedTrajectory::stamp)
  TimeNs received = 0;  // system time in the bench's callback
};

struct StatusRecord {
  RobotId robot = 0;
  std::uint64_t trajectory_seq = 0;
  double plan_time_ms = 0.0;
  AgentMode mode = AgentMode::kStarting;
  bool aeb_active = false;
  TimeNs received = 0;
};

// An agent entering fault mode (its status' detail says why).
struct FaultRecord {
  RobotId robot = 0;
  TimeNs received = 0;
  std::string detail;
};

struct Observer {
  std::mutex mutex;
  std::vector<TrajectoryRecord> trajectories;
  std::vector<StatusRecord> statuses;
  std::vector<FaultRecord> faults;
  std::map<RobotId, AgentMode> mode;  // the latest per robot
  std::set<RobotId> planning;         // robots heard on react/trajectory
};

// ---------------------------------------------------------------------------------------------
// Generated files.

std::string quoted(const fs::path& path) {
  std::string out = "\"";
  for (const char c : path.string()) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

struct RunFiles {
  fs::path dir;
  fs::path fleet;
  fs::path react;
  fs::path scenario;
  fs::path logs;
};

RunFiles write_run_files(const fs::path& dir, int n, int domain_id, double duration_s,
                         const config::SystemConfig& repo) {
  RunFiles f;
  f.dir = dir;
  f.fleet = dir / "fleet.yaml";
  f.react = dir / "react.yaml";
  f.scenario = dir / "scenario.yaml";
  f.logs = dir / "logs";
  fs::create_directories(f.logs);
  const std::string tag = "bench-" + std::to_string(::getpid()) + "-n" + std::to_string(n);

  std::ostringstream fleet;
  fleet << "# react_bench system: " << n << " robots, each on its own user-space CAN bus.\n"
        << "name: " << tag << "\n"
        << "robots:\n";
  for (int id = 1; id <= n; ++id) {
    fleet << "  - {id: " << id << ", can: {bus: udp, interface: " << tag << "-can" << id << "}}\n";
  }
  write_file(f.fleet, fleet.str());

  std::ostringstream react;
  react << "# react_bench system: the repository's vehicle, planner and DDS profile, this run's\n"
        << "# fleet and DDS domain.\n"
        << "fleet_file: " << quoted(fs::absolute(f.fleet)) << "\n"
        << "vehicle_file: " << quoted(fs::absolute(repo.vehicle_file)) << "\n"
        << "planner_file: " << quoted(fs::absolute(repo.planner_file)) << "\n"
        << "dds:\n"
        << "  domain_id: " << domain_id << "\n";
  if (repo.dds.profiles_file) {
    react << "  profiles_file: " << quoted(fs::absolute(*repo.dds.profiles_file)) << "\n";
  }
  react << "  participant_profile: " << quoted(repo.dds.participant_profile) << "\n";
  write_file(f.react, react.str());

  // Route long enough that the centre never reaches the goal during the run.
  const double length = kRouteSpeed * duration_s + 5.0;
  std::ostringstream s;
  s << std::fixed << std::setprecision(3);
  s << "# react_bench system: " << n << " robots in a " << std::min(kColumns, n)
    << "-column grid behind the start of a straight route in open space.\n"
    << "name: bench_n" << n << "\n"
    << "description: react_bench system, " << n << " robots\n"
    << "duration_s: " << duration_s << "\n"
    << "robots:\n";
  for (int i = 0; i < n; ++i) {
    const int column = i % kColumns;
    const int row = i / kColumns;
    const int columns = std::min(kColumns, n);
    const double y = (0.5 * (columns - 1) - column) * kLateral;
    const double x = -kFrontGap - row * kLongitudinal;
    s << "  - {id: " << i + 1 << ", pose: [" << x << ", " << y << ", 0.0]}\n";
  }
  s << "route:\n"
    << "  waypoints: [[0.0, 0.0], [" << length << ", 0.0]]\n"
    << "  speed: " << kRouteSpeed << "\n"
    << "goal:\n"
    << "  position: [" << length << ", 0.0]\n"
    << "  tolerance: 0.3\n"
    << "formation:\n"
    << "  initial_columns: " << std::min(kColumns, n) << "\n";
  write_file(f.scenario, s.str());
  return f;
}

// ---------------------------------------------------------------------------------------------
// Analysis.

json distribution(std::vector<double> v) {
  if (v.empty()) return {{"p50", nullptr}, {"p99", nullptr}, {"max", nullptr}, {"samples", 0}};
  return {{"p50", percentile(v, 0.5)},
          {"p99", percentile(v, 0.99)},
          {"max", percentile(v, 1.0)},
          {"samples", v.size()}};
}

// Planning cycles and missed ones, per robot from the trajectories it published (see
// kDefinitions["missed_cycles"]). Consecutive samples X, Y of one robot span
// slots = round((Y.stamp - X.stamp) / period) cycle slots and Y.seq - X.seq planner runs (the
// planner numbers every run, kept plans included, and the agent sends only new plans). A gap
// that crosses a window boundary counts in proportion to its part inside the window.
struct PlanningCount {
  double cycles = 0.0;
  double missed = 0.0;
  double unpublished = 0.0;      // runs not on the wire: kept previous plans, or lost samples
  std::vector<RobotId> stalled;  // no trajectory since kStallSeconds before the window's end,
                                 //   tail included: whether it planned cannot be told
  std::vector<RobotId> silent;   // no trajectory at all by the window's end
};

PlanningCount count_planning(const std::vector<TrajectoryRecord>& all,
                             const std::vector<RobotId>& ids, TimeNs w0, TimeNs w1,
                             double period_s) {
  PlanningCount count;
  const double period = period_s * 1e9;
  for (const RobotId id : ids) {
    std::vector<TrajectoryRecord> r;
    for (const TrajectoryRecord& t : all) {
      if (t.robot == id) r.push_back(t);
    }
    std::sort(r.begin(), r.end(), [](const auto& a, const auto& b) { return a.seq < b.seq; });
    if (r.empty() || r.front().stamp > w1) {
      const double slots = static_cast<double>(w1 - w0) / period;
      count.cycles += slots;
      count.missed += slots;
      count.silent.push_back(id);
      continue;
    }
    if (r.front().stamp > w0) {  // not planning yet when the window opened: all missed
      const double slots = static_cast<double>(r.front().stamp - w0) / period;
      count.cycles += slots;
      count.missed += slots;
    }
    for (std::size_t k = 1; k < r.size(); ++k) {
      const TrajectoryRecord& x = r[k - 1];
      const TrajectoryRecord& y = r[k];
      const TimeNs overlap = std::min(y.stamp, w1) - std::max(x.stamp, w0);
      const TimeNs gap = y.stamp - x.stamp;
      if (overlap <= 0 || gap <= 0) continue;
      const double share = static_cast<double>(overlap) / static_cast<double>(gap);
      const double slots = std::round(static_cast<double>(gap) / period);
      const double runs = static_cast<double>(y.seq - x.seq);
      count.cycles += share * std::max(slots, runs);
      count.missed += share * std::max(0.0, slots - runs);
      count.unpublished += share * (runs - 1.0);
    }
    const TrajectoryRecord& last = r.back();
    if (last.stamp < w1) {  // nothing after it, even in the tail: the robot stopped planning
      const double gap = static_cast<double>(w1 - last.stamp);
      const double inside = static_cast<double>(w1 - std::max(last.stamp, w0));
      const double late = std::max(0.0, std::round(gap / period - 1.0));
      count.cycles += inside / period;
      count.missed += late * inside / gap;
    }
    if (w1 - last.stamp > from_seconds(kStallSeconds)) count.stalled.push_back(id);
  }
  return count;
}

// The agents' own counters, from the line each logs when it stops (whole run).
json agent_counters(const Children& children) {
  static const std::regex line(
      R"((\d+) planning cycles \((\d+) late, (\d+) safety fallbacks\), (\d+) control cycles )"
      R"(\((\d+) late\), (\d+) AEB engagements)");
  static const std::regex stops(R"((\d+) stop plans)");
  long long sums[6] = {};
  long long stop_plans = 0;
  int reported = 0;
  for (const auto& c : children.all) {
    if (c->kind() != "agent") continue;
    std::ifstream in(c->log());
    for (std::string l; std::getline(in, l);) {
      std::smatch m;
      if (!std::regex_search(l, m, line)) continue;
      for (int i = 0; i < 6; ++i) sums[i] += std::stoll(m[i + 1].str());
      if (std::regex_search(l, m, stops)) stop_plans += std::stoll(m[1].str());
      ++reported;
      break;
    }
  }
  return {{"agents_reporting", reported},    {"planning_cycles", sums[0]},
          {"late_planning_cycles", sums[1]}, {"safety_fallbacks", sums[2]},
          {"control_cycles", sums[3]},       {"late_control_cycles", sums[4]},
          {"aeb_engagements", sums[5]},      {"stop_plans", stop_plans}};
}

const json kDefinitions = {
    {"window",
     "the measurement starts --warmup s after every robot has published a trajectory and the "
     "formation reference (react/formation) has started moving, and lasts --seconds"},
    {"cpu_percent",
     "(utime + stime) of the process over the window (/proc/PID/stat) / window length, in % of "
     "one core; agent_mean/agent_max over the N agents; total = sim_bridge + manager + agents "
     "(the system under test, without the bench); machine_busy: every process on the machine "
     "(/proc/stat), bench and other load included"},
    {"cpu_left_percent", "100 % x cores - total; cpu_left_share: that / (100 % x cores)"},
    {"udp_receive_buffer_errors",
     "UDP datagrams the kernel dropped because the receiving socket's buffer was full "
     "(/proc/net/snmp Udp RcvbufErrors, the whole machine; null if unreadable), in the window "
     "and over the run (from the launch to the last exit: discovery at start-up and shutdown "
     "included): samples and CAN frames lost before any reader saw them (the Fast DDS profile's "
     "receiveBufferSize; the UDP CAN bus asks for 1 MiB)"},
    {"rss_mib",
     "VmRSS at the window's end (/proc/PID/status); peak_rss_mib: VmHWM, the process's peak"},
    {"planning_cycles",
     "per robot, cycle slots of the planner period between consecutive trajectories in the "
     "window: round(gap between their stamps / period), or the planner runs between them if "
     "more"},
    {"missed_cycles",
     "cycle slots in which the planner did not run: per pair of consecutive trajectories X, Y of "
     "a robot, round((Y.stamp - X.stamp) / period) - (Y.seq - X.seq), at least 0. The planner "
     "numbers every run (kept plans too) and the agent sends only the new plans that leave the "
     "last one sent (planner.yaml publication), so a kept plan, one within the publication "
     "tolerance or a lost sample is not a miss; a cycle the agent's loop skipped because it woke "
     "a period late, or one without input (stale state), is. A gap > 1.5 periods with no run "
     "between is gap / period - 1 missed cycles, as in the agent's own 'late' counter"},
    {"unpublished_plans",
     "planner runs between consecutive received trajectories that never arrived: kept previous "
     "plans (safety fallback), new plans within planner.yaml's publication tolerance of the last "
     "one sent, or samples lost on the way (dds_samples_lost counts those DDS saw)"},
    {"latency_ms",
     "trajectory age at receipt: the bench's system time in its react/trajectory callback - "
     "sample.stamp. The agent stamps a plan when its solve has ended, just before it publishes "
     "it, so this is publication to callback"},
    {"plan_time_ms",
     "agent_status.plan_time_ms in the window, once per plan reported (robot, trajectory_seq); "
     "the agents report at 5 Hz, so about every fourth plan"},
    {"agents",
     "from react/agent_status: robots in mode fault, and robots braking (mode braking or AEB "
     "active), at any time in the window; faults_entered: every entry into mode fault with the "
     "agent's detail (times from the window's start); fault_reasons: the robots in fault in the "
     "window grouped by the detail of the last fault each entered"},
    {"stalled_robots",
     "robots with no trajectory from 1 s before the window's end until the processes stop"},
    {"agent_counters",
     "the agents' own counters over their whole run (start-up included), from the line each "
     "logs when it stops"},
    {"sim_bridge",
     "react_sim_bridge --json: its ground truth over its run (from the reference's start to the "
     "stop)"}};

std::string fmt(double v, int precision = 1) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << v;
  return out.str();
}

std::string fmt(const json& v, int precision = 1) {
  if (v.is_number()) return fmt(v.get<double>(), precision);
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_string()) return v.get<std::string>();
  return "-";
}

std::string pct(double v) { return fmt(v * 100.0, 1) + " %"; }

// ---------------------------------------------------------------------------------------------
// One run.

struct Context {
  fs::path bin_dir;
  config::SystemConfig repo;
  double seconds = 30.0;
  double warmup = 5.0;
  int cores = 1;
  fs::path base;  // runs go to base/n<N>
};

enum class Outcome { kMeasured, kFailed, kInterrupted };

struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Interrupted {};

// Waits until `deadline` or until `done()`; throws Interrupted on SIGINT/SIGTERM and Failure
// if a child has exited. Returns whether `done()` became true.
bool wait_until(app::ShutdownSignal& shutdown, Children& children, SteadyClock::time_point deadline,
                const std::function<bool()>& done) {
  for (;;) {
    if (done && done()) return true;
    if (Child* dead = children.dead()) {
      throw Failure(dead->name() + " exited (" + dead->exit_text() + "); its log " +
                    dead->log().string() + " ends:\n" + last_lines(dead->log(), 8));
    }
    const auto now = SteadyClock::now();
    if (now >= deadline) return false;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now);
    if (shutdown.wait(std::min<std::chrono::milliseconds>(kPoll, left + 1ms))) throw Interrupted{};
  }
}

json run_one(int n, int index, const Context& ctx, app::ShutdownSignal& shutdown,
             Outcome& outcome) {
  const int domain_id = 100 + static_cast<int>((::getpid() + index) % 101);
  const double duration_s = ctx.warmup + ctx.seconds + kScenarioMargin;
  json result = {{"robots", n}, {"domain_id", domain_id}};
  const RunFiles files =
      write_run_files(ctx.base / ("n" + std::to_string(n)), n, domain_id, duration_s, ctx.repo);
  result["files"] = files.dir.string();
  // The generated files load as the processes will load them.
  const config::SystemConfig system = config::load_system(files.react);
  const config::ScenarioConfig scenario = config::load_scenario(files.scenario);
  config::check_scenario_against_fleet(scenario, system.fleet);
  const double period_s = system.planner.period_s();
  std::vector<RobotId> ids = scenario.robot_ids();

  std::cerr << "react_bench system: " << n << " robots: starting (DDS domain " << domain_id
            << ", files and logs in " << files.dir.string() << ")\n";
  result["load_average_before"] = load_average();
  const std::string config_arg = files.react.string();
  const auto exe = [&](const char* name) { return (ctx.bin_dir / name).string(); };
  Children children;
  const long long udp_errors_at_launch = read_snmp("Udp", "RcvbufErrors");
  const auto launch_start = SteadyClock::now();
  for (const RobotId id : ids) {
    const fs::path log = files.logs / ("agent_" + std::to_string(id) + ".log");
    children.all.push_back(std::make_unique<Child>(
        "react_agent " + std::to_string(id), "agent",
        std::vector<std::string>{exe("react_agent"), "--config", config_arg, "--log-level",
                                 kChildLogLevel, "--robot-id", std::to_string(id)},
        log, log));
  }
  {
    const fs::path log = files.logs / "manager.log";
    children.all.push_back(std::make_unique<Child>(
        "react_manager", "manager",
        std::vector<std::string>{exe("react_manager"), "--config", config_arg, "--log-level",
                                 kChildLogLevel, "--scenario", files.scenario.string()},
        log, log));
  }
  const fs::path sim_json = files.dir / "sim_bridge.json";
  children.all.push_back(std::make_unique<Child>(
      "react_sim_bridge", "sim_bridge",
      std::vector<std::string>{exe("react_sim_bridge"), "--config", config_arg, "--log-level",
                               kChildLogLevel, "--scenario", files.scenario.string(),
                               "--max-duration", fmt(duration_s, 1), "--json"},
      sim_json, files.logs / "sim_bridge.log"));

  // The bench's own participant, after the fork()s (no DDS sockets to inherit).
  Observer observer;
  observer.trajectories.reserve(
      static_cast<std::size_t>(n * (ctx.warmup + ctx.seconds + 60.0) / period_s * 1.2));
  dds::ParticipantOptions participant_options =
      app::participant_options(system, "react_bench/system");
  auto participant = std::make_unique<dds::Participant>(participant_options);
  const dds::RobotRoster roster(ids);
  dds::Subscriber<dds::TrajectoryTopic>::Options trajectory_options;
  trajectory_options.roster = roster;
  trajectory_options.on_sample = [&observer](const PlannedTrajectory& t) {
    const TimeNs received = app::system_now();
    std::lock_guard lock(observer.mutex);
    observer.trajectories.push_back({t.robot_id, t.seq, t.stamp, received});
    observer.planning.insert(t.robot_id);
  };
  dds::Subscriber<dds::AgentStatusTopic>::Options status_options;
  status_options.roster = roster;
  status_options.on_sample = [&observer](const AgentStatus& s) {
    const TimeNs received = app::system_now();
    std::lock_guard lock(observer.mutex);
    observer.statuses.push_back(
        {s.robot_id, s.trajectory_seq, s.plan_time_ms, s.mode, s.aeb_active, received});
    const auto [last, first] = observer.mode.try_emplace(s.robot_id, s.mode);
    if (s.mode == AgentMode::kFault && (first || last->second != AgentMode::kFault)) {
      observer.faults.push_back({s.robot_id, received, s.detail});
    }
    last->second = s.mode;
  };
  auto formation_sub = std::make_unique<dds::Subscriber<dds::FormationTopic>>(
      *participant, dds::Subscriber<dds::FormationTopic>::Options::for_roster(roster));
  auto trajectory_sub =
      std::make_unique<dds::Subscriber<dds::TrajectoryTopic>>(*participant, trajectory_options);
  auto status_sub =
      std::make_unique<dds::Subscriber<dds::AgentStatusTopic>>(*participant, status_options);
  const auto release_dds = [&] {
    status_sub.reset();
    trajectory_sub.reset();
    formation_sub.reset();
    participant.reset();
  };

  std::optional<json> failure;
  TimeNs w0 = 0;
  TimeNs w1 = 0;
  std::map<pid_t, ProcSample> at_start;
  std::map<pid_t, ProcSample> at_end;
  ProcSample self_start, self_end;
  MachineSample machine_start, machine_end;
  double window_s = 0.0;
  dds::SubscriberStatistics dds_start, dds_end;
  try {
    // Start-up: every robot planning, and the formation reference's start time known.
    const double startup_limit = 30.0 + 1.0 * n;
    std::optional<TimeNs> reference_start;
    const bool started = wait_until(
        shutdown, children,
        launch_start + std::chrono::milliseconds(static_cast<long>(startup_limit * 1000)), [&] {
          if (!reference_start) {
            if (const std::optional<Formation> f = formation_sub->latest();
                f && f->reference_speed > 0.0) {
              reference_start =
                  f->reference_time - from_seconds(f->reference_arc_length / f->reference_speed);
            }
          }
          std::lock_guard lock(observer.mutex);
          return reference_start && observer.planning.size() == ids.size();
        });
    if (!started) {
      std::string missing;
      {
        std::lock_guard lock(observer.mutex);
        for (const RobotId id : ids) {
          if (observer.planning.count(id) == 0) missing += " " + std::to_string(id);
        }
      }
      throw Failure("not every robot planning after " + fmt(startup_limit, 0) + " s" +
                    (reference_start ? "" : " (no formation on react/formation)") +
                    (missing.empty() ? "" : "; no trajectory from robots" + missing));
    }
    const double startup_s = seconds_since(launch_start);
    result["startup_s"] = startup_s;
    const TimeNs open = std::max(app::system_now(), *reference_start) + from_seconds(ctx.warmup);
    std::cerr << "react_bench system: " << n << " robots: all planning after " << fmt(startup_s, 1)
              << " s; measuring " << fmt(ctx.seconds, 0) << " s\n";
    const auto open_steady =
        SteadyClock::now() + std::chrono::nanoseconds(open - app::system_now());
    wait_until(shutdown, children, open_steady, {});

    const auto sample_all = [&](std::map<pid_t, ProcSample>& out, ProcSample& self,
                                MachineSample& machine) {
      machine = read_machine();
      self = read_proc("self");
      for (const auto& c : children.all) out[c->pid()] = read_proc(std::to_string(c->pid()));
    };
    w0 = app::system_now();
    const auto w0_steady = SteadyClock::now();
    dds_start = trajectory_sub->statistics();
    sample_all(at_start, self_start, machine_start);
    wait_until(shutdown, children,
               w0_steady + std::chrono::milliseconds(static_cast<long>(ctx.seconds * 1000)), {});
    sample_all(at_end, self_end, machine_end);
    w1 = app::system_now();
    window_s = seconds_since(w0_steady);
    dds_end = trajectory_sub->statistics();
    wait_until(shutdown, children, SteadyClock::now() + kTail, {});  // the closing samples
  } catch (const Failure& e) {
    failure = json(e.what());
  } catch (const Interrupted&) {
    outcome = Outcome::kInterrupted;
  }

  std::cerr << "react_bench system: " << n << " robots: stopping\n";
  const auto stop_start = SteadyClock::now();
  children.stop();
  const double stop_s = seconds_since(stop_start);
  const long long udp_errors_at_stop = read_snmp("Udp", "RcvbufErrors");
  release_dds();

  json processes = {{"stop_s", stop_s}, {"sigkilled", json::array()}, {"exits", json::object()}};
  double slowest = 0.0;
  for (const auto& c : children.all) {
    processes["exits"][c->name()] = c->exit_text();
    if (c->killed()) processes["sigkilled"].push_back(c->name());
    if (auto s = c->stop_seconds()) slowest = std::max(slowest, *s);
  }
  processes["slowest_sigterm_exit_s"] = slowest;
  result["processes"] = processes;
  if (outcome == Outcome::kInterrupted) {
    result["ok"] = false;
    result["error"] = "interrupted";
    return result;
  }
  if (failure) {
    outcome = Outcome::kFailed;
    result["ok"] = false;
    result["error"] = *failure;
    return result;
  }

  // CPU and memory.
  const auto cpu_percent = [&](const ProcSample& a, const ProcSample& b) {
    return a.ok && b.ok ? 100.0 * (b.cpu_s - a.cpu_s) / window_s : 0.0;
  };
  double sim = 0.0, manager = 0.0, agents = 0.0, agent_max = 0.0;
  double rss_sim = 0.0, rss_manager = 0.0, rss_agents = 0.0, rss_agent_max = 0.0;
  double hwm_sim = 0.0, hwm_manager = 0.0, hwm_agents = 0.0, hwm_agent_max = 0.0;
  int threads_sim = 0, threads_manager = 0, threads_agent = 0;
  for (const auto& c : children.all) {
    const ProcSample& a = at_start[c->pid()];
    const ProcSample& b = at_end[c->pid()];
    const double cpu = cpu_percent(a, b);
    if (c->kind() == "sim_bridge") {
      sim = cpu;
      rss_sim = b.rss_mib;
      hwm_sim = b.hwm_mib;
      threads_sim = b.threads;
    } else if (c->kind() == "manager") {
      manager = cpu;
      rss_manager = b.rss_mib;
      hwm_manager = b.hwm_mib;
      threads_manager = b.threads;
    } else {
      agents += cpu;
      agent_max = std::max(agent_max, cpu);
      rss_agents += b.rss_mib;
      rss_agent_max = std::max(rss_agent_max, b.rss_mib);
      hwm_agents += b.hwm_mib;
      hwm_agent_max = std::max(hwm_agent_max, b.hwm_mib);
      threads_agent = std::max(threads_agent, b.threads);
    }
  }
  const double total = sim + manager + agents;
  const double capacity = 100.0 * ctx.cores;
  const double machine_total = machine_end.total - machine_start.total;
  const double machine_busy =
      machine_total > 0.0 ? capacity * (machine_end.busy - machine_start.busy) / machine_total
                          : 0.0;
  result["window_s"] = window_s;
  result["cpu_percent"] = {{"sim_bridge", sim},
                           {"manager", manager},
                           {"agent_mean", agents / n},
                           {"agent_max", agent_max},
                           {"agents_total", agents},
                           {"total", total},
                           {"bench", cpu_percent(self_start, self_end)},
                           {"machine_busy", machine_busy}};
  const auto difference = [](long long from, long long to) {
    return from < 0 || to < 0 ? json(nullptr) : json(to - from);
  };
  result["udp_receive_buffer_errors"] = {
      {"window",
       difference(machine_start.udp_receive_buffer_errors, machine_end.udp_receive_buffer_errors)},
      {"run", difference(udp_errors_at_launch, udp_errors_at_stop)}};
  result["cpu_left_percent"] = capacity - total;
  result["cpu_left_share"] = (capacity - total) / capacity;
  result["rss_mib"] = {{"sim_bridge", rss_sim},
                       {"manager", rss_manager},
                       {"agent_mean", rss_agents / n},
                       {"agent_max", rss_agent_max},
                       {"total", rss_sim + rss_manager + rss_agents}};
  result["peak_rss_mib"] = {{"sim_bridge", hwm_sim},
                            {"manager", hwm_manager},
                            {"agent_mean", hwm_agents / n},
                            {"agent_max", hwm_agent_max},
                            {"total", hwm_sim + hwm_manager + hwm_agents}};
  result["threads"] = {
      {"sim_bridge", threads_sim}, {"manager", threads_manager}, {"agent_max", threads_agent}};

  // Planning, latency.
  std::vector<TrajectoryRecord> trajectories;
  std::vector<StatusRecord> statuses;
  std::vector<FaultRecord> faults;
  {
    std::lock_guard lock(observer.mutex);
    trajectories = observer.trajectories;
    statuses = observer.statuses;
    faults = observer.faults;
  }
  const PlanningCount planning = count_planning(trajectories, ids, w0, w1, period_s);
  result["planning"] = {
      {"period_ms", period_s * 1e3},
      {"cycles", std::llround(planning.cycles)},
      {"missed_cycles", std::llround(planning.missed)},
      {"missed_share", planning.cycles > 0.0 ? planning.missed / planning.cycles : 0.0},
      {"unpublished_plans", std::llround(planning.unpublished)},
      {"dds_samples_lost", dds_end.samples_lost - dds_start.samples_lost},
      {"dds_deadline_missed", dds_end.deadline_missed - dds_start.deadline_missed},
      {"stalled_robots", planning.stalled},
      {"silent_robots", planning.silent}};
  std::vector<double> latency;
  std::size_t received = 0;
  for (const TrajectoryRecord& t : trajectories) {
    if (t.received < w0 || t.received > w1) continue;
    ++received;
    latency.push_back(ms_between(t.received, t.stamp));
  }
  // One plan time per plan an agent reported (robot, trajectory_seq), whatever its mode.
  std::vector<double> plan_ms;
  std::set<std::pair<RobotId, std::uint64_t>> reported;
  for (const StatusRecord& s : statuses) {
    if (s.received < w0 || s.received > w1 || !(s.plan_time_ms > 0.0)) continue;
    const std::pair<RobotId, std::uint64_t> key{s.robot, s.trajectory_seq};
    if (!reported.insert(key).second) continue;
    plan_ms.push_back(s.plan_time_ms);
  }
  // The agents' modes: faulted or braking in the window, and every fault they entered.
  std::set<RobotId> faulted, braking;
  for (const StatusRecord& s : statuses) {
    if (s.received < w0 || s.received > w1) continue;
    if (s.mode == AgentMode::kFault) faulted.insert(s.robot);
    if (s.mode == AgentMode::kBraking || s.aeb_active) braking.insert(s.robot);
  }
  json fault_list = json::array();
  std::map<RobotId, const FaultRecord*> latest_fault;  // entered by the window's end
  std::map<std::string, int> entries_in_window;
  for (const FaultRecord& f : faults) {
    fault_list.push_back({{"robot", f.robot},
                          {"at_s_from_window_start", ms_between(f.received, w0) * 1e-3},
                          {"detail", f.detail}});
    if (f.received <= w1) latest_fault[f.robot] = &f;
    if (f.received >= w0 && f.received <= w1) ++entries_in_window[f.detail];
  }
  // Why the robots faulted in the window were in fault: the last fault each entered.
  std::map<std::string, std::vector<RobotId>> reasons;
  for (const RobotId id : faulted) {
    const auto f = latest_fault.find(id);
    reasons[f == latest_fault.end() ? std::string("?") : f->second->detail].push_back(id);
  }
  json reason_list = json::array();
  for (const auto& [detail, robots] : reasons) {
    reason_list.push_back(
        {{"detail", detail}, {"robots", robots}, {"entries_in_window", entries_in_window[detail]}});
  }
  result["agents"] = {{"faulted_in_window", faulted},
                      {"braking_in_window", braking},
                      {"fault_reasons", reason_list},
                      {"faults_entered", fault_list}};
  result["trajectory_samples"] = received;
  result["latency_ms"] = distribution(latency);
  result["plan_time_ms"] = distribution(plan_ms);
  result["agent_counters"] = agent_counters(children);

  std::ifstream sim_in(sim_json);
  std::stringstream sim_text;
  sim_text << sim_in.rdbuf();
  json sim_metrics = json::parse(sim_text.str(), nullptr, false);
  if (sim_metrics.is_discarded())
    sim_metrics = json("no JSON on its stdout (" + sim_json.string() + ")");
  result["sim_bridge"] = sim_metrics;
  result["ok"] = true;
  return result;
}

// ---------------------------------------------------------------------------------------------
// The table.

void print_table(const json& report, std::ostream& out) {
  const json& results = report["results"];
  out << "react_bench system: " << fmt(report["seconds"], 0) << " s window per run after "
      << fmt(report["warmup_s"], 0) << " s warm-up; " << report["cores"].get<int>() << " cores ("
      << 100 * report["cores"].get<int>() << " % CPU); planner "
      << fmt(report["planner_rate_hz"], 0) << " Hz; open space, " << kColumns
      << " columns, route speed " << fmt(kRouteSpeed, 1) << " m/s\n\n";
  std::vector<const json*> runs;
  for (const json& r : results) runs.push_back(&r);
  using Cell = std::function<std::string(const json&)>;
  const auto at = [](const json& r, const char* a, const char* b) -> const json& {
    static const json none;
    if (!r.contains(a) || !r[a].is_object() || !r[a].contains(b)) return none;
    return r[a][b];
  };
  const std::vector<std::pair<std::string, Cell>> rows = {
      {"CPU % sim_bridge", [&](const json& r) { return fmt(at(r, "cpu_percent", "sim_bridge")); }},
      {"CPU % manager", [&](const json& r) { return fmt(at(r, "cpu_percent", "manager")); }},
      {"CPU % agent mean / max",
       [&](const json& r) {
         return fmt(at(r, "cpu_percent", "agent_mean")) + " / " +
                fmt(at(r, "cpu_percent", "agent_max"));
       }},
      {"CPU % agents total",
       [&](const json& r) { return fmt(at(r, "cpu_percent", "agents_total")); }},
      {"CPU % total (system)", [&](const json& r) { return fmt(at(r, "cpu_percent", "total")); }},
      {"CPU % left (share)",
       [&](const json& r) {
         if (!r.contains("cpu_left_percent")) return std::string("-");
         return fmt(r["cpu_left_percent"]) + " (" + pct(r["cpu_left_share"].get<double>()) + ")";
       }},
      {"CPU % bench / machine busy",
       [&](const json& r) {
         return fmt(at(r, "cpu_percent", "bench")) + " / " +
                fmt(at(r, "cpu_percent", "machine_busy"));
       }},
      {"UDP datagrams dropped, window / run",
       [&](const json& r) {
         const auto count = [&](const char* part) {
           const json& v = at(r, "udp_receive_buffer_errors", part);
           return v.is_number() ? fmt(v, 0) : std::string("-");
         };
         return count("window") + " / " + count("run");
       }},
      {"RSS MiB sim_bridge / manager",
       [&](const json& r) {
         return fmt(at(r, "rss_mib", "sim_bridge")) + " / " + fmt(at(r, "rss_mib", "manager"));
       }},
      {"RSS MiB agent mean / max",
       [&](const json& r) {
         return fmt(at(r, "rss_mib", "agent_mean")) + " / " + fmt(at(r, "rss_mib", "agent_max"));
       }},
      {"RSS MiB total (peak)",
       [&](const json& r) {
         return fmt(at(r, "rss_mib", "total")) + " (" + fmt(at(r, "peak_rss_mib", "total")) + ")";
       }},
      {"planning cycles", [&](const json& r) { return fmt(at(r, "planning", "cycles"), 0); }},
      {"missed cycles (share)",
       [&](const json& r) {
         const json& share = at(r, "planning", "missed_share");
         return fmt(at(r, "planning", "missed_cycles"), 0) + " (" +
                (share.is_number() ? fmt(share.get<double>() * 100.0, 2) + " %" : "-") + ")";
       }},
      {"unpublished (DDS lost)",
       [&](const json& r) {
         return fmt(at(r, "planning", "unpublished_plans"), 0) + " (" +
                fmt(at(r, "planning", "dds_samples_lost"), 0) + ")";
       }},
      {"robots faulted / braking",
       [&](const json& r) {
         const json& f = at(r, "agents", "faulted_in_window");
         const json& b = at(r, "agents", "braking_in_window");
         return (f.is_array() ? std::to_string(f.size()) : std::string("-")) + " / " +
                (b.is_array() ? std::to_string(b.size()) : std::string("-"));
       }},
      {"stalled robots",
       [&](const json& r) {
         const json& s = at(r, "planning", "stalled_robots");
         return s.is_array() ? std::to_string(s.size()) : std::string("-");
       }},
      {"latency ms p50 / p99 / max",
       [&](const json& r) {
         return fmt(at(r, "latency_ms", "p50"), 2) + " / " + fmt(at(r, "latency_ms", "p99"), 2) +
                " / " + fmt(at(r, "latency_ms", "max"), 1);
       }},
      {"plan time ms p50 / p99",
       [&](const json& r) {
         return fmt(at(r, "plan_time_ms", "p50"), 2) + " / " + fmt(at(r, "plan_time_ms", "p99"), 2);
       }},
      {"trajectory samples",
       [&](const json& r) { return fmt(r.value("trajectory_samples", json()), 0); }},
      {"agents: late plan / ctrl",
       [&](const json& r) {
         return fmt(at(r, "agent_counters", "late_planning_cycles"), 0) + " / " +
                fmt(at(r, "agent_counters", "late_control_cycles"), 0);
       }},
      {"agents: fallbacks / plans",
       [&](const json& r) {
         return fmt(at(r, "agent_counters", "safety_fallbacks"), 0) + " / " +
                fmt(at(r, "agent_counters", "planning_cycles"), 0);
       }},
      {"agents: stop plans (in fault)",
       [&](const json& r) { return fmt(at(r, "agent_counters", "stop_plans"), 0); }},
      {"sim: collisions", [&](const json& r) { return fmt(at(r, "sim_bridge", "collisions"), 0); }},
      {"sim: f_e mean / max",
       [&](const json& r) {
         return fmt(at(r, "sim_bridge", "mean_formation_error"), 3) + " / " +
                fmt(at(r, "sim_bridge", "max_formation_error"), 3);
       }},
      {"sim: min robot distance m",
       [&](const json& r) { return fmt(at(r, "sim_bridge", "min_robot_distance"), 3); }},
      {"start-up s / stop s",
       [&](const json& r) {
         return fmt(r.value("startup_s", json()), 1) + " / " + fmt(at(r, "processes", "stop_s"), 1);
       }},
      {"SIGKILLed processes",
       [&](const json& r) {
         const json& k = at(r, "processes", "sigkilled");
         return k.is_array() ? std::to_string(k.size()) : std::string("-");
       }},
  };
  constexpr int kLabel = 30;
  constexpr int kCell = 24;
  out << std::left << std::setw(kLabel) << "";
  for (const json* r : runs) {
    out << "  " << std::right << std::setw(kCell)
        << std::to_string((*r)["robots"].get<int>()) + " robots";
  }
  out << "\n";
  for (const auto& [label, cell] : rows) {
    out << std::left << std::setw(kLabel) << label;
    for (const json* r : runs) out << "  " << std::right << std::setw(kCell) << cell(*r);
    out << "\n";
  }
  for (const json* r : runs) {
    if (!r->value("ok", false)) {
      out << "\n"
          << (*r)["robots"].get<int>() << " robots: FAILED: " << r->value("error", std::string("?"))
          << "\n";
    }
    const json& reasons = at(*r, "agents", "fault_reasons");
    if (reasons.is_array()) {
      for (const json& f : reasons) {
        out << (*r)["robots"].get<int>()
            << " robots: in fault in the window: " << f["robots"].size() << " robots "
            << f["robots"].dump() << " (" << f["entries_in_window"].get<int>()
            << " entries in the window): " << f["detail"].get<std::string>() << "\n";
      }
    }
    const json& killed = at(*r, "processes", "sigkilled");
    if (killed.is_array() && !killed.empty()) {
      out << (*r)["robots"].get<int>() << " robots: needed SIGKILL: " << killed.dump() << "\n";
    }
  }
  out << "\nload average before each run:";
  for (const json* r : runs) {
    if (r->contains("load_average_before")) out << " " << (*r)["load_average_before"].dump();
  }
  out << "\nDefinitions (--json prints them too):\n";
  for (const auto& [key, text] : kDefinitions.items()) {
    out << "  " << key << ": " << text.get<std::string>() << "\n";
  }
}

}  // namespace

fs::path default_bench_bin_dir() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path(".") : self.parent_path();
}

fs::path default_bench_config_dir() {
#ifdef REACT_SOURCE_DIR
  const fs::path source = fs::path(REACT_SOURCE_DIR) / "config";
  if (fs::exists(source / "react.yaml")) return source;
#endif
  // An executable in <repository>/build/bin.
  const fs::path beside = default_bench_bin_dir() / ".." / ".." / "config";
  if (fs::exists(beside / "react.yaml")) return beside.lexically_normal();
  return "config";
}

int run_system_bench(const SystemBenchOptions& options, std::ostream& out) {
  // First, before any thread: SIGINT/SIGTERM become requests the waits see, so that the bench
  // stops its processes itself.
  app::ShutdownSignal shutdown;
  if (options.robots.empty() || !(options.seconds > 0.0) || !(options.warmup >= 0.0)) {
    std::cerr << "react_bench system: --robots must be non-empty, --seconds > 0, --warmup >= 0\n";
    return 2;
  }
  Context ctx;
  ctx.bin_dir = options.bin_dir.empty() ? default_bench_bin_dir() : options.bin_dir;
  ctx.seconds = options.seconds;
  ctx.warmup = options.warmup;
  ctx.cores = usable_cores();
  for (const char* exe : {"react_agent", "react_manager", "react_sim_bridge"}) {
    if (::access((ctx.bin_dir / exe).c_str(), X_OK) != 0) {
      std::cerr << "react_bench system: " << (ctx.bin_dir / exe).string()
                << " is missing or not executable (--bin DIR; build react_agent, react_manager "
                   "and react_sim_bridge)\n";
      return 2;
    }
  }
  const fs::path config_file =
      options.config_file.empty() ? default_bench_config_dir() / "react.yaml" : options.config_file;
  const fs::path config_dir = config_file.parent_path();
  try {
    ctx.repo = config::load_system(config_file);
  } catch (const std::exception& e) {
    std::cerr << "react_bench system: --config " << config_file.string() << ": " << e.what()
              << "\n";
    return 2;
  }

  // Where the runs' files go: --keep DIR, or a temporary directory removed at the end.
  struct TempDir {
    fs::path path;
    ~TempDir() {
      std::error_code ec;
      if (!path.empty()) fs::remove_all(path, ec);
    }
  } temp;
  if (!options.keep_dir.empty()) {
    ctx.base = fs::absolute(options.keep_dir);
    fs::create_directories(ctx.base);
  } else {
    std::string pattern = (fs::temp_directory_path() / "react-bench-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      std::cerr << "react_bench system: mkdtemp " << pattern << ": " << std::strerror(errno)
                << "\n";
      return 2;
    }
    temp.path = pattern;
    ctx.base = temp.path;
  }

  json report = {{"bench", "system"},
                 {"seconds", options.seconds},
                 {"warmup_s", options.warmup},
                 {"cores", ctx.cores},
                 {"planner_rate_hz", ctx.repo.planner.rate_hz},
                 {"bin", fs::absolute(ctx.bin_dir).string()},
                 {"config_dir", fs::absolute(config_dir).string()},
                 {"definitions", kDefinitions},
                 {"results", json::array()}};
  if (!options.keep_dir.empty()) report["kept"] = ctx.base.string();
  int code = 0;
  for (std::size_t i = 0; i < options.robots.size(); ++i) {
    Outcome outcome = Outcome::kMeasured;
    json result;
    try {
      result = run_one(options.robots[i], static_cast<int>(i), ctx, shutdown, outcome);
    } catch (const std::exception& e) {  // files, configuration, spawning, DDS
      outcome = Outcome::kFailed;
      result = {{"robots", options.robots[i]}, {"ok", false}, {"error", e.what()}};
    }
    if (outcome == Outcome::kFailed) {
      code = 1;
      std::cerr << "react_bench system: " << options.robots[i]
                << " robots: failed: " << result.value("error", std::string("?"))
                << (options.keep_dir.empty() ? " (--keep DIR keeps the logs)" : "") << "\n";
    }
    if (options.keep_dir.empty()) result.erase("files");
    report["results"].push_back(result);
    if (outcome == Outcome::kInterrupted) {
      code = 130;
      break;
    }
  }
  if (options.json) {
    out << report.dump(2) << "\n";
  } else {
    print_table(report, out);
  }
  return code;
}

}  // namespace react::bench
