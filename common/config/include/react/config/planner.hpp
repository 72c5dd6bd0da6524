#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "react/formation/laplacian.hpp"

// Parameters of JSTP, the per-robot joint spatio-temporal trajectory planner (paper Sec. IV,
// eq. equ-optimization), from config/planner.yaml (reference in docs/configuration.md). Every key
// is optional; the defaults follow the paper.
namespace react::config {

// The planned trajectory: M quintic pieces, each sampled K times by the penalty terms
// (planner.yaml horizon).
struct PlanningHorizon {
  // duration_s: initial total duration T_Sigma [s], > 0; default 4.0 (the planner takes longer
  // for a goal farther than (1 - dynamics_margin) max_speed covers in it).
  double duration_s = 4.0;
  int pieces = 8;             // pieces M, 2..64; default 8
  int samples_per_piece = 8;  // samples_per_piece K, >= 1; default 8

  bool operator==(const PlanningHorizon&) const = default;
};

// The weight vector lambda of the six penalty terms (planner.yaml weights). The collision terms
// are an order of magnitude above the others (paper Sec. IV-D).
struct CostWeights {
  double inter = 10000.0;  // inter: inter-robot collision P_inter, >= 0; default 10000
  double obs = 10000.0;    // obs: obstacle avoidance P_obs, >= 0; default 10000
  double dyn = 1000.0;     // dyn: dynamical feasibility P_dyn, >= 0; default 1000
  double form = 100.0;     // form: formation maintenance P_form, >= 0; default 100
  double ctrl = 1.0;       // ctrl: control effort (jerk) P_ctrl, >= 0; default 1
  double time = 10.0;      // time: total time P_time, >= 0; default 10

  bool operator==(const CostWeights&) const = default;
};

// Safety distances of the collision terms (planner.yaml collision).
struct CollisionCost {
  double d_thr_wmr = 0.35;     // d_thr_wmr: inter-robot threshold [m], > 0; default 0.35
  double d_thr_obs = 0.30;     // d_thr_obs: obstacle threshold [m], > 0; default 0.30
  double inter_robot_b = 0.7;  // inter_robot_b: b of E = diag(1, b), in (0, 1); default 0.7

  bool operator==(const CollisionCost&) const = default;
};

// How the formation error f_e = ||L - L*||_F^2 builds its Laplacians: the formation library's
// own enum, so the planner takes the loaded value as it is.
using formation::LaplacianKind;

// The formation term (planner.yaml formation).
struct FormationCost {
  double a = 1.0;  // a: a of W = diag(a, 1) in the edge weights, > 0; default 1.0
  LaplacianKind laplacian = LaplacianKind::kNormalized;  // laplacian: normalized | plain;
                                                         //   default normalized
  int neighbours = 8;  // neighbours: robots nearest by slot in each robot's formation graph,
                       //   >= 0, 0 = all (the paper's complete graph); default 8

  bool operator==(const FormationCost&) const = default;
};

// Ceres line-search L-BFGS (planner.yaml solver).
struct SolverSettings {
  int max_iterations = 20;            // max_iterations, >= 1; default 20
  double time_cap_ms = 20.0;          // time_cap_ms [ms], > 0 and < 1000 / rate_hz; default 20
  double function_tolerance = 1e-10;  // function_tolerance, >= 0; default 1e-10
  double gradient_tolerance = 1e-6;   // gradient_tolerance, >= 0; default 1e-6
  int lbfgs_memory = 8;               // lbfgs_memory (L-BFGS rank), >= 1; default 8

  bool operator==(const SolverSettings&) const = default;
};

// The explicit collision check of the result (planner.yaml safety).
struct SafetyCheck {
  double check_step_s = 0.02;       // check_step_s: time step [s], > 0 and <= horizon.duration_s;
                                    //   default 0.02
  double check_horizon_s = 1.5;     // check_horizon_s: how far ahead a plan is checked [s], >= 0,
                                    //   0 = to its end; default 1.5
  double severity_time_s = 0.5;     // severity_time_s: with nothing safe, a clearance broken now
                                    //   weighs as much as one (1 + t / this) times as deep t from
                                    //   now [s], > 0; default 0.5 (SafetyLimits::severity_time_s)
  double obstacle_horizon_s = 4.0;  // obstacle_horizon_s: how far ahead the tracked obstacles
                                    //   are checked [s], >= 0; default 4.0
                                    //   (SafetyLimits::obstacle_horizon_s)

  bool operator==(const SafetyCheck&) const = default;
};

// A robot held at rest or facing the wrong way (planner.yaml recovery;
// RobotPlannerOptions::max_slow_down, back_out_*, turn_around_*).
struct Recovery {
  double max_slow_down = 1.25;       // max_slow_down: a candidate from rest refused for the speed
                                     //   or acceleration limit is taken slowed down in time by up
                                     //   to this factor, >= 1 (1: never); default 1.25
  double back_out_after_s = 1.0;     // back_out_after_s: a robot at rest, its candidates refused
                                     //   this long (the last for an obstacle's clearance), backs
                                     //   straight up [s], >= 0 (0: never); default 1.0
  double back_out_distance_m = 0.2;  // back_out_distance_m: by this much [m], > 0; default 0.2
  double back_out_speed_mps = 0.2;   // back_out_speed_mps: at this peak speed [m/s], in (0,
                                     //   kMaxBackOutSpeed]; default 0.2
  double turn_around_distance_m = 1.0;  // turn_around_distance_m: a robot reversing towards a
                                        //   goal farther behind it than this turns round
                                        //   forward [m], >= 0 (0: never); default 1.0
  double turn_around_after_s = 1.0;     // turn_around_after_s: once it has reversed this long
                                        //   [s], > 0; default 1.0
  double turn_around_speed_mps = 0.5;   // turn_around_speed_mps: at this peak speed [m/s], > 0;
                                        //   default 0.5

  bool operator==(const Recovery&) const = default;
};

// Giving way (planner.yaml give_way; RobotPlannerOptions::give_way_*): a robot at its slot makes
// room for one held off its own.
struct GiveWay {
  double distance_m = 0.3;  // distance_m: a robot within this of its slot is at it [m], > 0;
                            //   default 0.3
  double room_m = 0.25;     // room_m: the room it gives a robot held off its slot, beyond
                            //   d_thr_wmr [m], >= 0 (0: never); default 0.25
  double after_s = 2.0;     // after_s: once that robot has stood off its slot this long [s],
                            //   >= 0; default 2.0

  bool operator==(const GiveWay&) const = default;
};

// The tracking controller's fastest reverse command [m/s] (TrackingOptions::max_reverse_speed's
// default, in react_vehicle): a back-out faster than this could not be followed.
inline constexpr double kMaxBackOutSpeed = 0.3;

// react/trajectory's deadline [s] (TrajectoryTopic::qos in react_dds, which this library does
// not depend on; a dds test keeps the two equal): publication.max_interval_s stays below it.
inline constexpr double kTrajectoryDeadlineS = 0.2;

// Which new plans go on react/trajectory (planner.yaml publication; PlanPublicationOptions).
struct PlanPublication {
  double tolerance_m = 0.02;     // tolerance_m: a plan within this of the last one sent over the
                                 //   window is not sent [m], >= 0 (0 sends every new plan);
                                 //   default 0.02
  double window_s = 1.5;         // window_s: how far ahead the two are compared [s], > 0;
                                 //   default 1.5
  double max_interval_s = 0.15;  // max_interval_s: a plan is sent at least this often [s], > 0
                                 //   and < react/trajectory's deadline (0.2 s); default 0.15

  bool operator==(const PlanPublication&) const = default;
};

// config/planner.yaml.
struct PlannerConfig {
  std::string source;     // file it was loaded from (for messages); not a key
  double rate_hz = 20.0;  // rate_hz: replanning rate [Hz], > 0; default 20
  // continuity_tolerance_mps: a plan starts from the previous one's velocity and acceleration
  // while the measured velocity is within this of it [m/s], >= 0 (0: always the measured
  // state); default 0.3 (RobotPlannerOptions::continuity_tolerance)
  double continuity_tolerance_mps = 0.3;
  PlanningHorizon horizon;      // horizon: optional
  CostWeights weights;          // weights: optional
  CollisionCost collision;      // collision: optional
  FormationCost formation;      // formation: optional
  SolverSettings solver;        // solver: optional
  SafetyCheck safety;           // safety: optional
  PlanPublication publication;  // publication: optional
  Recovery recovery;            // recovery: optional
  GiveWay give_way;             // give_way: optional

  // 1 / rate_hz [s].
  double period_s() const { return 1.0 / rate_hz; }

  // Compares every field, `source` included.
  bool operator==(const PlannerConfig&) const = default;
};

// Reads and validates a planner file. Throws ConfigError.
PlannerConfig load_planner(const std::filesystem::path& file);
// The same from text; `source_name` names it in errors. Throws ConfigError.
PlannerConfig parse_planner(std::string_view yaml, std::string_view source_name);

}  // namespace react::config
