#pragma once

#include <map>
#include <span>
#include <string>

#include "react/config/scenario.hpp"
#include "react/core/obstacles.hpp"
#include "react/core/occupancy_grid.hpp"
#include "react/core/robot_state.hpp"
#include "react/core/trajectory.hpp"
#include "react/formation/moving_formation.hpp"
#include "react/render/run_record.hpp"
#include "react/vehicle/options.hpp"

// Fills a render::RunRecord from a run's ground truth as it goes: the sim_bridge (from its
// bodies and the topics it reads) and the in-process harness (from its own state) call it the
// same way, so their pictures are drawn from the same data.
namespace react::sim {

struct RunRecorderOptions {
  vehicle::VehicleOptions vehicle;  // body outlines
  double snapshot_period_s = 0.1;   // > 0; default 0.1 s (the video's 10 frames per second)
  double plan_sample_step_s = 0.2;  // planned trajectories are drawn through points this far
                                    //   apart in time, up to their end; default 0.2 s
};

// What one robot is doing at a step, beyond its state.
struct RobotActivity {
  const PlannedTrajectory* plan = nullptr;  // its latest plan (null: none)
  bool aeb = false;
  bool fault = false;
};

class RunRecorder {
 public:
  // The world: the map with the static obstacles burned in, and the scenario's route and goal.
  // `start`: the run's start on the stamps' clock; the record's times are relative to it.
  RunRecorder(const RunRecorderOptions& options, const config::ScenarioConfig& scenario,
              const OccupancyGrid& grid, TimeNs start = 0);

  // The run's start, when it is only known once the run is under way (before any add_step).
  void set_start(TimeNs start) { start_ = start; }

  // A new formation took effect at `now` (marks the f_e plot).
  void formation_changed(TimeNs now);

  // One step at `now` (stamps' clock): every robot's true state, what each is
  // doing (by id, optional), the formation followed (may be null) and f_e if measured. A
  // snapshot is taken when snapshot_period_s has passed since the last one.
  void add_step(TimeNs now, std::span<const RobotState> robots,
                const std::map<RobotId, RobotActivity>& activity,
                const formation::MovingFormation* formation, const TrackedObstacles& obstacles,
                std::optional<double> formation_error);

  // Whether add_step(now, ...) would take a snapshot (callers can skip gathering activity).
  bool snapshot_due(TimeNs now) const {
    return !last_snapshot_ || now - *last_snapshot_ >= from_seconds(options_.snapshot_period_s);
  }

  const render::RunRecord& record() const { return record_; }
  render::RunRecord take() { return std::move(record_); }

 private:
  RunRecorderOptions options_;
  TimeNs start_;
  render::RunRecord record_;
  std::optional<TimeNs> last_snapshot_;
};

}  // namespace react::sim
