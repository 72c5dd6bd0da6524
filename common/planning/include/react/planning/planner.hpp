#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "react/core/ids.hpp"
#include "react/core/obstacles.hpp"
#include "react/core/result.hpp"
#include "react/core/time.hpp"
#include "react/core/trajectory.hpp"
#include "react/formation/formation_error.hpp"
#include "react/planning/guide_path.hpp"
#include "react/planning/jstp.hpp"
#include "react/planning/safety.hpp"
#include "react/planning/terms.hpp"
#include "react/trajectory/minco.hpp"

// One robot's planning step (paper Sec. IV, the 20 Hz loop of formation maintenance): build the
// JSTP problem from the robot's state, its formation slot at the horizon, the other robots'
// latest trajectories and the obstacles; warm-start from the previous trajectory; solve; verify
// the result (Sec. IV-D (4)) and fall back to the previous or a braking trajectory if needed, or
// to a plan out of a moving obstacle's way (yield_to_obstacles).
//
// Pure with respect to time: the caller gives `now` (no clock is read). Not thread-safe (one
// planner per robot). Members are reused from cycle to cycle; the per-cycle allocations left are
// the solver's own and the returned trajectory.
namespace react::planning {

// lambda of paper eq. equ-optimization (planner.yaml weights.*).
struct PlannerWeights {
  double inter = 10000.0;
  double obs = 10000.0;
  double dyn = 1000.0;
  double form = 100.0;
  double ctrl = 1.0;
  double time = 10.0;
};

// SafetyLimits with min_robot_distance = d_thr_wmr (0.35 m), min_obstacle_clearance = d_thr_obs
// (0.30 m), the vehicle limits below (1.0 m/s, 2.0 m/s^2, 3.64 1/m), a check horizon of 1.5 s and
// an obstacle horizon of 4 s (the planning horizon).
SafetyLimits default_planner_safety_limits();

struct RobotPlannerOptions {
  RobotId robot_id = 0;            // written into the planned trajectories
  std::uint32_t formation_id = 0;  // likewise
  int pieces = 8;                  // M, in [2, PlannedTrajectory::kMaxPieces]
  // Planning horizon [s]: initial durations horizon / M, or longer where the goal is farther
  // than (1 - dynamics_margin) max_speed covers in it (the guess then keeps that speed).
  double horizon_s = 4.0;
  int samples_per_piece = 8;  // K_i, >= 1
  PlannerWeights weights;
  double d_thr_wmr = 0.35;        // collision.d_thr_wmr [m]
  double d_thr_obs = 0.30;        // collision.d_thr_obs [m]
  double penalty_margin = 0.08;   // the penalties start at d_thr + margin (they are soft)
  double inter_robot_b = 0.7;     // b of E = diag(1, b); with 0.5 the interlaced
                                  //   diagonal neighbours (0.6 x 0.3 m) sit inside
                                  //   d_thr_wmr + penalty_margin
  double max_speed = 1.0;         // vehicle limits [m/s]
  double max_acceleration = 2.0;  // [m/s^2]
  double max_curvature = 3.642;   // [1/m], tan(0.5) / 0.15
  // eps of P_dyn's curvature (v x a) / (|v|^2 + eps^2)^(3/2) (DynamicsTermOptions), which
  // underestimates the true curvature by (v^2 / (v^2 + eps^2))^(3/2) at speed v. Must keep
  // penalty_covers_curvature_check(). With 0.02 the penalty started 6 % above the limit at the
  // check's 0.05 m/s, and robots creeping into their slots had plan after plan refused for
  // curvature (transition, 2026-12-18: 28.1 s to the goal and 487 fallbacks; with 0.01 24.5 s
  // and 280).
  double curvature_speed_epsilon = 0.01;
  // P_dyn penalises beyond (1 - dynamics_margin) * limit, in [0, 1): like penalty_margin, so
  // that the soft penalty keeps the limits the safety check enforces.
  double dynamics_margin = 0.15;
  formation::FormationErrorOptions formation{};  // Laplacian kind and a
  double formation_f_max = 1.0;                  // see FormationTermOptions
  // The formation graph each robot's P_form is built on (paper Sec. II-A: G = (V, E), E a
  // subset of V x V): the robot and the formation_neighbours robots whose slots are nearest to
  // its own (ties by slot index), >= 0; 0 = every robot, the paper's complete graph. For
  // N <= formation_neighbours + 1 both are the same graph; for larger fleets this bounds the
  // O(N^2) cost per sample of f_e.
  int formation_neighbours = 8;
  bool optimize_durations = true;  // false: JSTP-Spatial
  // The start state's velocity and acceleration come from the previous trajectory at `now`
  // while its velocity there is within this of the measured one [m/s], >= 0 (0: always the
  // measured state); the position is always the measured one. Replanning every cycle from a
  // robot at rest, whose measured acceleration is 0, starts every plan at rest with zero
  // acceleration: the controller tracks the first 50 ms of each, which barely move, and the
  // robot never gets going (robot 6 of dynamic_obstacle after an AEB stop, 2026-12-18). From the
  // previous trajectory's state the plan goes on where the last one was; a robot that does not
  // follow it (held by the AEB, or blocked) is planned from its measured state again, and the
  // previous trajectory is then not kept as the safety fallback either. Default
  // 0.3: above the drive's lag behind a reference accelerating at a_max (2 m/s^2 x its 0.1 s
  // speed time constant). A robot driving against the previous trajectory's direction (both
  // faster than safety.curvature_min_speed) does not follow it, however close the velocities
  // (planner_test.cpp: RobotPlanner.ARobotDrivingAgainstItsPlanDoesNotFollowIt).
  double continuity_tolerance = 0.3;
  // Move a goal that lies within d_thr_obs + penalty_margin of an obstacle (static point, or a
  // dynamic obstacle predicted to the horizon) radially out of it: a goal inside an obstacle
  // makes every trajectory ending there unsafe, and the safety check would reject them all.
  // Likewise out of d_thr_wmr + penalty_margin + room of a robot given room (others_room).
  bool adjust_goal = true;
  // Guide path (DESIGN.md: an optimiser stuck beside an obstacle stops the robot; "seed from a
  // collision-free path"): with static obstacle points or tracked obstacles, a grid search (A*,
  // 8-connected) from the robot to the goal around the points and the stretch each tracked
  // obstacle sweeps over the horizon, grown by d_thr_obs, gives a third initial guess
  // (the path resampled evenly over the initial guess's duration) next to the warm start and the
  // straight line; the cheapest of them is used (GuidePathSearch, with clearance d_thr_obs).
  // guide_cell: the search grid's cell [m], > 0 (0: no guide); guide_margin: how far the search box
  // extends beyond the robot and the goal [m], >= 0.
  double guide_cell = 0.1;
  double guide_margin = 1.0;
  // Yielding: when the candidate is not safe and a tracked obstacle would break the clearance of
  // the robot standing where it is within safety.obstacle_horizon_s, four more plans are solved,
  // on either side of the obstacle's track: on to the goal past the obstacle (the goal moved out
  // of its track where it lies on it), and to rest at a yield_point beside the track; the least
  // unsafe of all (SafePlan::unsafety) is used. A robot in a moving obstacle's way plans out of
  // it, braking is the last resort (planner_test.cpp: AHeadOnObstacleIsYieldedToAndPassed). Each
  // of the four solves is capped at a quarter of solver.time_cap_s, so that a cycle takes at most
  // twice the cap.
  bool yield_to_obstacles = true;
  // Slowing down: a candidate from rest (|v| under safety.curvature_min_speed) refused for the
  // speed or acceleration limit is slowed down in time, by at most max_slow_down (>= 1; 1:
  // never), and taken where that passes (unsafety zero). Slower by a factor s, the same path has
  // its speeds divided by s and its accelerations by s^2, and a start at rest stays at rest (a
  // moving one would start at v0 / s, off the robot's state). The penalties are soft, and a robot
  // far behind its slot had candidates 5-7 % over the acceleration limit refused cycle after
  // cycle while it stood (planner_test.cpp:
  // RobotPlanner.ACandidateOverTheAccelerationLimitIsSlowedDown).
  double max_slow_down = 1.25;
  // Backing out: a robot at rest (|v| under safety.curvature_min_speed) whose candidates have
  // been refused for back_out_after_s [s] (0: never), with its heading known, backs straight up
  // by back_out_distance [m] at a peak speed of back_out_speed [m/s] (a rest-to-rest quintic,
  // within (1 - dynamics_margin) max_acceleration) where that is safe (unsafety zero), and drives
  // it to its end while it stays safe. A car-like robot at rest facing an obstacle inside its
  // clearance cannot turn away on the spot: every plan from there comes closer first. Only a
  // robot whose candidate is refused for a static obstacle's clearance backs out; one held by
  // another robot's clearance waits for that robot to move, rather than fall behind its slot
  // (planner_test.cpp: RobotPlanner.ARobotHeldAtRestBacksOutWhereThatIsSafe). back_out_speed must
  // not exceed the tracking controller's max_reverse_speed.
  double back_out_after_s = 1.0;
  double back_out_distance = 0.2;
  double back_out_speed = 0.2;
  // Turning round: a robot with its heading known that has driven in reverse (faster than
  // safety.curvature_min_speed against its heading) for turn_around_after_s [s] (> 0), its goal
  // behind it, farther than turn_around_distance [m] (0: never) and moving away from it, brakes
  // to rest, stands kTurnAroundSettleS (0.3 s, planner.cpp), and turns round forward on an arc
  // of radius 1 / ((1 - dynamics_margin) max_curvature) until it faces the goal: towards the
  // goal's side, else the other way, where the whole turn is safe (unsafety zero to its end). Its
  // peak speed is turn_around_speed [m/s] (> 0), at most (1 - dynamics_margin) max_speed and the
  // speed at which the arc's centripetal acceleration is half of (1 - dynamics_margin)
  // max_acceleration. It is driven while it stays safe, to its end or until the robot faces the
  // goal (to within 45 degrees) with the candidate passing the check; a turn not taken is tried
  // again after turn_around_after_s. The tracking controller reverses to a plan behind the robot,
  // and reversing lines the robot's rear up with the plan: a robot that once faced backwards
  // would reverse along the route at the controller's reverse speed and fall behind its slot
  // (planner_test.cpp: RobotPlanner.ARobotReversingTowardsAFarGoalTurnsRound; montecarlo_test.cpp:
  // MonteCarlo.ARobotFacingBackwardsTurnsRoundAndKeepsUp).
  double turn_around_distance = 1.0;
  double turn_around_after_s = 1.0;
  double turn_around_speed = 0.5;
  // Giving way (agent::FormationPlanner, PlannerInput::others_room): a robot within
  // give_way_distance [m] (> 0) of its slot keeps give_way_room [m] (>= 0; 0: never) more than
  // d_thr_wmr from each robot held off its own slot (standing farther than give_way_distance
  // from it for give_way_after_s [s], >= 0), in P_inter and with its goal moved out as far
  // (adjust_goal), until that robot is at its slot. A car-like robot still on its way among
  // settled ones has no room to turn in at d_thr_wmr: between two robots of a column of the
  // interlaced formation, 0.6 m apart, it comes closer to one whichever way it drives, and its
  // plans are refused (formation_planner_test.cpp: FormationPlanner.*Room*; experiment_test.cpp:
  // Experiment.ARobotBoxedInAmongSettledOnesReachesItsSlot). A robot that only waits, for a
  // moving obstacle to pass, does not stand give_way_after_s and pushes nobody about.
  double give_way_distance = 0.3;
  double give_way_room = 0.25;
  double give_way_after_s = 2.0;
  // Solver caps (max_iterations, time_cap_s, tolerances, first_step, lbfgs_memory).
  // samples_per_piece, weight_ctrl, weight_time and optimize_durations are taken from the
  // fields above.
  JstpOptions solver{};
  // The explicit check. Keep min_robot_distance / min_obstacle_clearance equal to d_thr_wmr /
  // d_thr_obs when changing those.
  SafetyLimits safety = default_planner_safety_limits();
};

// One cycle's input. Pointers are not owned and may be null (= none).
struct PlannerInput {
  TimeNs now = 0;
  // Own state at `now` (world frame); heading [rad], NaN when unknown (yield_point then takes
  // the velocity's direction).
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double heading = std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  Eigen::Vector2d acceleration = Eigen::Vector2d::Zero();
  // The robot's formation slot at now + horizon and its velocity there (the caller computes it).
  Eigen::Vector2d goal_position = Eigen::Vector2d::Zero();
  Eigen::Vector2d goal_velocity = Eigen::Vector2d::Zero();

  const std::vector<PlannedTrajectory>* others = nullptr;  // the other robots' latest plans
  // Per entry of *others (or empty: none), how much more than d_thr_wmr P_inter keeps from it
  // [m], >= 0: the room a robot at its slot gives one held off its own (give_way_*, decided by
  // agent::FormationPlanner). The safety check keeps d_thr_wmr from every robot.
  std::span<const double> others_room;
  const std::vector<Eigen::Vector2d>* static_points = nullptr;
  const std::vector<TrackedObstacle>* obstacles = nullptr;  // constant-velocity prediction
  TimeNs obstacles_stamp = 0;

  // P_form (optional): the desired formation (one column per robot, e.g. slot offsets), this
  // robot's column, and per column the robot's latest trajectory (size cols or empty; the
  // ego's entry and unknown ones null). P_form is inactive until every other column is given.
  const Eigen::Matrix2Xd* formation_offsets = nullptr;
  int formation_index = -1;
  std::span<const PlannedTrajectory* const> formation_trajectories;

  // Optional seed path for the initial guess (used instead of the warm start when given):
  // seed_path[k] at now + k * seed_step_s, then straight on to the goal at the end of the
  // initial guess (the horizon, or longer for a far goal: horizon_s).
  const std::vector<Eigen::Vector2d>* seed_path = nullptr;
  double seed_step_s = 0.0;
};

// The weighted terms of the objective at the solution (the sampled ones recomputed with the
// solver's trapezoidal rule); total() equals JstpResult::cost up to rounding.
struct PlannerTermValues {
  double inter = 0.0;
  double obs = 0.0;
  double dyn = 0.0;
  double form = 0.0;
  double ctrl = 0.0;
  double time = 0.0;
  double total() const { return inter + obs + dyn + form + ctrl + time; }
};

// Where a cycle's optimisation starts. kRefusedCandidate: the last cycle's candidate, which the
// safety check refused (RobotPlanner::initial_guess).
enum class InitialGuess { kWarmStart, kSeedPath, kStraightLine, kGuidePath, kRefusedCandidate };

// "the warm start", "the seed path", "the straight line", "the guide path", "the refused
// candidate" (planner_test.cpp: InitialGuess.HasAName).
std::string_view to_string(InitialGuess guess);

struct PlannerOutput {
  SafePlan plan;  // what the robot executes (start_time = now for kOptimized)
  InitialGuess initial_guess = InitialGuess::kStraightLine;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();  // the tail position used (after adjust_goal)
  bool goal_adjusted = false;
  // The start velocity and acceleration were the previous trajectory's (continuity_tolerance).
  bool continued_previous = false;
  bool solver_ok = false;       // false: JSTP failed (solver_error); the plan is a fallback
  std::string solver_error;     // empty when solver_ok
  JstpResult solver;            // stats of the solve (iterations, evaluations, cost, time_capped)
  PlannerTermValues terms;      // at the solution (zero when !solver_ok)
  PlannedTrajectory candidate;  // the optimised trajectory before the safety check
};

// One line on a cycle's safety fallback for the logs: what was used instead of the candidate
// and why the candidate failed, e.g. "braking: the candidate too close to an obstacle: 0.291
// against 0.300 at +1.42 s" (or the solver's error, or a tracked obstacle over the obstacle
// horizon for a candidate that passes the check, or a back-out or turn driven on past one);
// "" when the candidate was used (planner_test.cpp: DescribeFallback.*).
std::string describe_fallback(const PlannerOutput& output, TimeNs now);

// Why a cycle did not take its candidate, in a few words: "the solver failed", "a tracked
// obstacle over the obstacle horizon" (the candidate passes the check) or the check's violation
// (to_string); "" when the candidate was taken (outcome kOptimized).
std::string_view refusal_reason(const PlannerOutput& output);

// Whether P_dyn's curvature penalty starts no later than the safety check rejects: at every
// speed the check looks at (>= safety.curvature_min_speed), a curvature above
// safety.max_curvature is penalised, (1 - dynamics_margin) max_curvature <=
// (v^2 / (v^2 + eps^2))^(3/2) safety.max_curvature at v = curvature_min_speed (the worst one).
// RobotPlanner refuses options without it.
bool penalty_covers_curvature_check(const RobotPlannerOptions& options);

// The formation columns P_form is built on for robot `ego`: ego and the `neighbours` columns
// whose offsets are nearest to ego's (ties by index), in ascending order; every column when
// neighbours is 0 or there are no more than neighbours + 1 (RobotPlannerOptions::
// formation_neighbours).
std::vector<int> formation_neighbourhood(const Eigen::Matrix2Xd& offsets, int ego, int neighbours);

// Where a robot at `position` yields to an obstacle centred at `centre` and moving with
// `velocity` (non-zero): at `reach` from the obstacle's track on `side` (+1: left of it, -1:
// right), and, so that a car-like robot can get there, moved on along the track (away from the
// obstacle) by the length an S-bend of radius `turn_radius` takes for the part of the sideways
// move across the robot's heading (NaN: unknown, taken as all of it).
Eigen::Vector2d yield_point(const Eigen::Vector2d& position, double heading,
                            const Eigen::Vector2d& centre, const Eigen::Vector2d& velocity,
                            double reach, int side, double turn_radius);

class RobotPlanner {
 public:
  // Throws std::invalid_argument on bad options (also those the terms reject).
  explicit RobotPlanner(const RobotPlannerOptions& options = {});

  // One planning cycle. Errors (nothing changes): non-finite state or goal, bad formation input
  // (index out of range, trajectory count != columns, non-finite offsets). A failed solve is not
  // an error: the safety fallback is returned with solver_ok = false.
  Result<PlannerOutput> plan(const PlannerInput& input);

  // The plan while the robot does not drive its plans (its agent in mode starting, fault or
  // braking: the drives not up, stopped or stopping, no fresh state, or the AEB braking), for the
  // others to plan round: braking
  // from the measured (p, v, a) at time `at` to rest at `deceleration` [m/s^2] (what the robot
  // brakes with: its drives' profile deceleration, or their quick stop), then standing until the
  // check horizon after `now` (braking_trajectory), numbered as the next plan. A plan optimised
  // from the robot's state would tell the others that it drives on. It becomes the previous plan,
  // so that the first plan after the fault starts from it (standing), not from a plan the robot
  // did not drive. Errors (nothing changes): a non-finite state, `at` after `now`, a deceleration
  // not finite and > 0.
  Result<PlannedTrajectory> stop(const Eigen::Vector2d& position, const Eigen::Vector2d& velocity,
                                 const Eigen::Vector2d& acceleration, TimeNs at, TimeNs now,
                                 double deceleration);

  // The trajectory chosen in the last cycle (warm start and kKeptPrevious source).
  const std::optional<PlannedTrajectory>& previous() const { return previous_; }
  void set_previous(std::optional<PlannedTrajectory> previous) { previous_ = std::move(previous); }
  void reset() {
    previous_.reset();
    refused_.reset();
    refusals_in_a_row_ = 0;
    held_since_.reset();
    reversing_since_.reset();
    manoeuvre_end_.reset();
  }

  const RobotPlannerOptions& options() const { return options_; }

 private:
  void initial_guess(const PlannerInput& input, PlannerOutput& output);
  // The previous trajectory exists and runs at `now` (warm start, start-state continuity).
  bool previous_covers(TimeNs now) const {
    return previous_ && !previous_->pieces.empty() && previous_->start_time <= now &&
           now < previous_->end_time();
  }
  // The initial guess along guess_path_ (vertex k at k * step), then straight on to the goal
  // at `duration`, the guess's total duration (M pieces of duration / M).
  void guess_along_path(double step, double duration);
  double guess_cost() const;  // the objective at problem_'s initial guess
  // Replaces the initial guess by the guide path's (from the robot to the goal, problem_.tail,
  // evenly resampled as the M - 1 initial points) if there is one and it is cheaper than
  // best_cost (the current guess's cost).
  void try_guide_path(const PlannerInput& input, PlannerOutput& output, double best_cost);
  // Replaces the initial guess by the last cycle's refused candidate (its own points and
  // durations from now on) if it is cheaper, once kContinueAfterRefusals cycles in a row have
  // refused the same candidate (planner.cpp).
  void try_refused_candidate(const PlannerInput& input, PlannerOutput& output);
  // Adds to guide_points_ what `obstacle` (tracked, t_obs after its stamp) sweeps over the
  // horizon under its constant-velocity prediction; a non-finite obstacle adds nothing.
  void add_swept_disc(const TrackedObstacle& obstacle, double t_obs);
  Result<bool> prepare_formation(const PlannerInput& input);
  Eigen::Vector2d adjusted_goal(const PlannerInput& input) const;
  // The start acceleration MINCO and the fallbacks use: the measured one, scaled back to
  // max_acceleration if it is beyond. A drive ramping at its full acceleration is measured at
  // or (by noise) over the limit, and a start beyond it makes every candidate fail the safety
  // check in its first instants.
  Eigen::Vector2d feasible_start_acceleration(const Eigen::Vector2d& a) const;
  PlannerTermValues term_values(const JstpResult& result);
  // The tracked obstacle that would break the clearance of the robot standing at `input`'s
  // position soonest within safety.obstacle_horizon_s, if any.
  const TrackedObstacle* obstacle_coming_at(const PlannerInput& input) const;
  // yield_to_obstacles: solves the plans to rest beside `obstacle` and takes the least unsafe
  // into output.plan where it is less unsafe than output.plan.
  void try_yield(const PlannerInput& input, const TrackedObstacle& obstacle,
                 const SafetyEnvironment& environment, PlannerOutput& output);
  // max_slow_down: replaces output.plan by the candidate slowed down in time where that passes.
  void try_slowed_candidate(const PlannerInput& input, const Eigen::Vector2d& start_velocity,
                            const SafetyEnvironment& environment, PlannerOutput& output);
  // A back-out or turn in progress (manoeuvre_end_) goes on into output.plan while the robot
  // follows it and it stays safe; returns whether it does.
  bool go_on_with_manoeuvre(const PlannerInput& input, const SafetyEnvironment& environment,
                            PlannerOutput& output);
  // back_out_after_s: counts how long the robot has been held at rest, and takes the back-out
  // into output.plan where it is safe.
  void try_back_out(const PlannerInput& input, const SafetyEnvironment& environment,
                    PlannerOutput& output);
  // turn_around_distance: counts how long the robot has reversed with its goal far behind it,
  // and takes the turn into output.plan where it is safe; returns whether it does.
  bool try_turn_around(const PlannerInput& input, const SafetyEnvironment& environment,
                       PlannerOutput& output);

  RobotPlannerOptions options_;
  JstpSolver solver_;
  JstpSolver yield_solver_;  // solver_'s options with a quarter of its time cap (try_yield)
  ObstacleTerm obstacle_term_;
  InterRobotTerm inter_term_;
  DynamicsTerm dynamics_term_;
  std::optional<FormationTerm> formation_term_;
  Eigen::Matrix2Xd formation_offsets_;  // what formation_term_ was built from
  int formation_index_ = -1;
  std::vector<int> formation_columns_;  // term column -> formation column (the neighbourhood)
  bool formation_active_ = false;

  JstpProblem problem_;
  trajectory::MincoS3 minco_;
  std::vector<Eigen::Vector2d> guess_path_;  // seed / straight-line polyline
  Eigen::Matrix2Xd warm_points_;             // the warm start while the straight line is tried
  Eigen::Matrix2Xd best_points_;             // the cheapest guess so far
  // The guide path search (none when guide_cell is 0), its input (the static points without
  // the tracked obstacles' returns, and the tracked obstacles' sweeps) and its polyline;
  // reused: no allocation once grown.
  std::optional<GuidePathSearch> guide_search_;
  std::vector<Eigen::Vector2d> guide_points_;
  std::vector<Eigen::Vector2d> guide_path_;
  std::optional<PlannedTrajectory> previous_;
  // The last cycle's candidate if the safety check refused it, else none. A robot that stands
  // on a kept plan gets the same inputs every cycle: restarted from the same guesses, the solver
  // returns the same candidate, refused the same way, for ever (a robot at rest with its goal
  // behind it: an acceleration of 2.30 against 2.00 at +0.12 s, 20 of 20 cycles; the
  // obstacle_rich jams as processes). Started from the refused candidate, each cycle's solve goes
  // on where the last one stopped.
  std::optional<PlannedTrajectory> refused_;
  SafetyReport last_refusal_;  // why refused_ was refused
  int refusals_in_a_row_ = 0;  // cycles in a row that refused the same candidate (planner.cpp)
  std::optional<TimeNs> held_since_;       // at rest with no candidate taken since (try_back_out)
  std::optional<TimeNs> reversing_since_;  // reversing, the goal far behind (try_turn_around)
  std::optional<TimeNs> manoeuvre_end_;    // the back-out or turn in progress ends then
  PlanOutcome manoeuvre_ = PlanOutcome::kBackOut;  // which of the two
  Eigen::VectorXd best_durations_;                 // the durations of best_points_'s guess
  std::uint64_t seq_ = 0;
};

}  // namespace react::planning
