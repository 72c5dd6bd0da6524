#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "react/config/scenario.hpp"
#include "react/core/time.hpp"
#include "react/dds/participant.hpp"
#include "react/manager/formation_manager.hpp"
#include "react/manager/from_config.hpp"
#include "react/manager/membership.hpp"

// The react_manager process's object (core class / node wrapper / thin main): FormationManager
// wired to DDS. It reads react/robot_state, react/map and react/obstacles, and publishes
// react/formation (reliable, transient-local: late joiners get the current one).
//
// Start in any order: the formation reference (the virtual centre) starts moving only once
// every robot of the scenario has reported its state, every robot's agent is ready and the map
// has arrived, `start_delay` after that, so the agents have the formation before it moves.
// Until then tick() says what it waits for. Once started it does not wait for a robot whose
// agent is gone or in fault: it forms the formation among the others (Membership), and takes
// the robot back when its restarted agent reports (which catches up from the transient-local
// formation).
//
// Restarted (a crash, an update), it goes on without a jump in formation id or reference: with
// `state_file`, every formation it publishes is kept there (dds::save_sample), and a manager
// that finds agents following the formation the file holds resumes it (FormationManager::
// resume) and publishes it again, unchanged, for agents that have none; the next formation has
// the next id. Agents following a formation the manager has no state of are never restarted
// from the route's start: it says so and publishes nothing (SystemFaults.AKilledManager...).
namespace react::manager {

struct ManagerNodeOptions {
  double rate_hz = 2.0;        // formation decisions per second, > 0; default 2
  double start_delay_s = 2.0;  // from "everything heard" to the centre moving [s], >= 0; 2
  // A robot state older than this is stale: decisions wait (and say so) [s]; default 1.
  double state_timeout_s = 1.0;
  bool wait_for_map = true;  // the map on react/map before the first formation; default true
  // Every robot's agent ready (react/agent_status mode idle or following: drives up, own state
  // fresh) before the first formation; default true. Off: agents may join late.
  bool wait_for_agents = true;
  // Once started: who is left out of the formation while its agent is gone or in fault, and
  // taken back when it reports again (Membership). A robot left out may have a stale state: it
  // stands where it was last seen.
  MembershipOptions membership;
  // Where the last published formation is kept, to resume it after a restart; default none.
  std::optional<std::filesystem::path> state_file;
};

// What one tick did, for the log and tests.
struct ManagerTick {
  bool started = false;        // the reference is running (a formation exists)
  bool published = false;      // a new formation went out
  std::string waiting_for;     // non-empty while not started: what is missing
  std::optional<Error> error;  // the manager refused this tick's input (state unchanged)
  std::uint32_t formation_id = 0;
  int columns = 0;
  std::set<RobotId> left_out;  // robots left out of the formation (Membership)
  bool resumed = false;        // this tick resumed the state file's formation
};

class ManagerNode {
 public:
  // Errors (DdsError, std::invalid_argument): DDS entities cannot be created, bad options, a
  // state file that exists but cannot be read or holds no valid formation of this fleet.
  ManagerNode(dds::Participant& participant, const config::ScenarioConfig& scenario,
              const ManagerNodeOptions& options = {});
  ~ManagerNode();
  ManagerNode(const ManagerNode&) = delete;
  ManagerNode& operator=(const ManagerNode&) = delete;

  // One decision at `now` (system time).
  ManagerTick tick(TimeNs now);

  const ManagerNodeOptions& options() const { return options_; }

 private:
  struct Io;
  // The formation the agents follow (the highest id any heard agent reports), 0: none.
  std::uint32_t followed_formation() const;
  // A restarted manager's first tick: resume the state file's formation `followed`.
  void resume(TimeNs now, std::uint32_t followed, ManagerTick& tick);
  // Publishes `formation` and keeps it in the state file.
  void publish(const Formation& formation, ManagerTick& tick);

  ManagerNodeOptions options_;
  ManagerSetup setup_;
  std::unique_ptr<Io> io_;
  std::optional<FormationManager> manager_;
  Membership membership_;
  std::optional<Formation> saved_;  // the state file's formation, read at construction
  std::optional<TimeNs> first_tick_;
};

}  // namespace react::manager
