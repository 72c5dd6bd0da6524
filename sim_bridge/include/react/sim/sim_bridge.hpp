#pragma once

#include <filesystem>
#include <memory>
#include <optional>

#include "react/config/fleet.hpp"
#include "react/config/scenario.hpp"
#include "react/core/time.hpp"
#include "react/dds/participant.hpp"
#include "react/render/run_record.hpp"
#include "react/sim/run_summary.hpp"
#include "react/vehicle/options.hpp"

// The react_sim_bridge process's object (DESIGN "sim_bridge"): the hardware and the world of a
// scenario, over DDS and CAN.
//  - Each robot of the scenario gets virtual CiA 402 drives (traction, steering) on its CAN bus
//    (fleet.yaml), served by one thread per bus; its body follows the drives' measured wheel
//    speed and steering angle through the kinematic bicycle model (the drives carry the
//    actuator lag: vehicle.yaml actuators as their motor time constants).
//  - Publishes the map (react/map, once: transient-local), every robot's pose (react/robot_state,
//    the motion-capture stand-in, every physics step), each robot's 2-D LiDAR scan (react/scan)
//    and the scripted obstacles (react/obstacles).
//  - Ground truth: reads react/formation, react/trajectory and react/agent_status, and computes
//    the run's metrics (RunSummary) and record (for rendering). The run starts when the first
//    formation's reference starts moving and ends at the goal (plus settle_s) or after the
//    scenario's duration.
namespace react::sim {

struct SimBridgeOptions {
  double physics_rate_hz = 100.0;         // bodies, robot states and metrics, > 0; default 100
  double scan_rate_hz = 10.0;             // LiDAR, > 0; default 10
  double obstacle_rate_hz = 20.0;         // react/obstacles, > 0; default 20
  double settle_s = 1.0;                  // the run goes on this long after the goal [s]; default 1
  double max_duration_s = 0.0;            // > 0: end the run earlier than the scenario's duration
  bool record = false;                    // keep the run's record (for --render); default false
  double seed_conflict_tolerance = 0.05;  // seed_path_conflicts' tolerance [m]
  // The run ends unstarted (RunPhase::kFinished, started() false) when no formation has
  // started it this long after the first step [s], > 0; default 120: a missing manager or an
  // agent that never gets ready must not hang a simulation forever.
  double start_timeout_s = 120.0;
};

// Where the run is.
enum class RunPhase : std::uint8_t {
  kWaiting,   // no formation yet (agents and manager starting)
  kRunning,   // the formation reference is moving
  kFinished,  // goal reached and settled, or out of time
};

class SimBridge {
 public:
  // Errors (std::runtime_error, dds::DdsError) naming what failed: a scenario robot not in the
  // fleet, a map that does not load, a bus that does not open, DDS.
  SimBridge(dds::Participant& participant, const config::ScenarioConfig& scenario,
            const config::FleetConfig& fleet, const vehicle::VehicleOptions& vehicle,
            const SimBridgeOptions& options = {});
  ~SimBridge();
  SimBridge(const SimBridge&) = delete;
  SimBridge& operator=(const SimBridge&) = delete;

  // One physics step at `now` (system time; call at physics_rate_hz). Returns the phase after it.
  RunPhase step(TimeNs now);

  RunPhase phase() const;
  // Whether the run started (a formation's reference moved); false after a start timeout.
  bool started() const;
  // The metrics so far (final once kFinished).
  RunSummary summary() const;
  // The record so far (empty unless options.record).
  const render::RunRecord& record() const;
  const config::ScenarioConfig& scenario() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace react::sim
