#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "react/core/obstacles.hpp"
#include "react/core/time.hpp"
#include "react/core/trajectory.hpp"
#include "react/formation/formation_error.hpp"
#include "react/planning/sampled_term.hpp"
#include "react/planning/terms_trajectory.hpp"

// The sampled penalty terms of JSTP (paper Sec. IV-C): P_obs, P_inter, P_dyn and P_form. Each
// gives the pointwise value g at one sample, already multiplied by its weight lambda (and cubed
// where the paper cubes it), and adds dg/d(p, v, a, j, tau) to the gradient; the sampler applies
// the trapezoidal weights T_i / K_i omega_j and the chain rule to (c, T).
//
// Common conventions:
// - Frames: every position is in the world frame; tau [s] is the time since the ego trajectory's
//   start, whose absolute time (TimeNs) the terms that query time-dependent data are given.
// - Options mirror config/planner.yaml and vehicle.yaml (PlannerConfig / VehicleConfig field
//   names); the library does not depend on react_config. Constructors throw
//   std::invalid_argument on invalid options.
// - Non-finite sample state (p, v, a, tau as far as the term reads them): evaluate() returns a
//   quiet NaN and leaves the gradient untouched, so that the caller (e.g. a Ceres cost) reports a
//   failed evaluation. Non-finite input data (obstacles, trajectories) is rejected by the setters
//   (skipped, with the count or a false return), never stored.
// - evaluate() does not allocate and is deterministic. The setters reuse their storage (they
//   allocate only when a set grows beyond every earlier size).
// - Set-up (setters) and evaluate() must not run concurrently; FormationTerm additionally uses a
//   mutable workspace, so one FormationTerm must not be evaluated from two threads at once.
//
// Every penalty below is the paper's cubic hinge with the violation taken relative to its
// threshold, h(x; R) = phi(max(R^2 - x^2, 0) / R^2) (for limits: max(x^2 - R^2, 0) / R^2), with
// phi(s) = s^3 for s <= 1 and 3 s - 2 beyond (C^1; only limits get beyond 1). phi(g / R^2) is the
// paper's g^3 times the constant R^-6, which lambda absorbs; it lets one set of weights suit
// distances, speeds and curvatures, and keeps wild initial guesses from costing 1e15.
namespace react::planning {

// ---------------------------------------------------------------------------------------------
// P_obs (eq. equ-p-obs). With Delta = p - p_obs(tau) and a threshold R,
//
//   g = weight * [ sum_{dynamic k} h(|Delta_k|; R_k) + h(|Delta_s|; R_s) ]
//
// where s is the static point nearest to p (only the nearest, as in the paper) with R_s =
// d_thr_obs, and a dynamic obstacle k is predicted with constant velocity,
// p_obs,k(tau) = position_k + velocity_k (t0 + tau), t0 = the time from the obstacles' stamp to
// the ego trajectory's start. Its radius is treated as extra clearance: R_k = d_thr_obs + radius_k
// (so the penalty stays smooth and monotone inside the obstacle, unlike a distance to the
// boundary). Gradient: p and, for dynamic obstacles, tau (dg/dtau = -dg/dp . velocity_k).
struct ObstacleTermOptions {
  double weight = 10000.0;  // lambda_obs (weights.obs), finite >= 0
  double d_thr_obs = 0.30;  // collision.d_thr_obs [m], finite > 0
};

class ObstacleTerm final : public SampledTerm {
 public:
  explicit ObstacleTerm(const ObstacleTermOptions& options = {});

  // Replaces the static obstacle points (world frame, e.g. the robot's LiDAR points transformed
  // by its pose). Non-finite points are skipped. Returns the number kept.
  std::size_t set_static_points(std::span<const Eigen::Vector2d> points);
  // Replaces the dynamic obstacles. `time_offset_s` is t0: the ego trajectory's start minus the
  // obstacles' stamp [s] (positive when the stamp is older). Obstacles with a non-finite
  // position, velocity or radius, or a negative radius, are skipped. Returns the number kept.
  std::size_t set_dynamic_obstacles(std::span<const TrackedObstacle> obstacles,
                                    double time_offset_s);
  // The same with t0 = trajectory_start - obstacles.stamp.
  std::size_t set_dynamic_obstacles(const TrackedObstacles& obstacles, TimeNs trajectory_start);
  void clear();

  std::size_t num_static_points() const { return static_points_.size(); }
  std::size_t num_dynamic_obstacles() const { return dynamic_.size(); }
  const ObstacleTermOptions& options() const { return options_; }

  double evaluate(const SampleState& state, SampleGradient& gradient) const override;

 private:
  struct Dynamic {
    Eigen::Vector2d origin;    // predicted position at tau = 0: position + velocity * t0
    Eigen::Vector2d velocity;  // [m/s]
    double threshold_sq;       // (d_thr_obs + radius)^2
  };

  ObstacleTermOptions options_;
  double threshold_sq_;  // d_thr_obs^2
  std::vector<Eigen::Vector2d> static_points_;
  std::vector<Dynamic> dynamic_;
};

// ---------------------------------------------------------------------------------------------
// P_inter. With the other robots' planned trajectories p_l (absolute start times, evaluated at
// the global time trajectory_start + tau), Delta_l = p - p_l(tau) and E = diag(1, b),
//
//   g = weight * sum_l h(|E Delta_l|; d_thr_wmr).
//
// E is applied in the world frame, as the paper writes it (its x/y are the world axes; it is not
// rotated into either robot's heading). A trajectory that has ended holds its last point (and
// one not yet started its first), with velocity zero there. Gradient: p and tau (through
// p_l'(tau), the other trajectory's velocity).
struct InterRobotTermOptions {
  double weight = 10000.0;     // lambda_inter (weights.inter), finite >= 0
  double d_thr_wmr = 0.35;     // collision.d_thr_wmr [m], finite > 0
  double inter_robot_b = 0.5;  // collision.inter_robot_b: b of E = diag(1, b), in (0, 1]
};

class InterRobotTerm final : public SampledTerm {
 public:
  explicit InterRobotTerm(const InterRobotTermOptions& options = {});

  // Forgets the other robots and sets the ego trajectory's absolute start time (tau = 0).
  void reset(TimeNs trajectory_start);
  // Adds another robot's trajectory, kept d_thr_wmr + room [m] away (room >= 0: more clearance
  // for this one, e.g. a robot held off its slot that one at its slot gives way to). Returns
  // false (and ignores it) if it is invalid (see TimedTrajectory::assign) or room is not finite
  // and >= 0.
  bool add_robot(const PlannedTrajectory& trajectory, double room = 0.0);
  // reset(trajectory_start), then add_robot for each. Returns the number kept.
  std::size_t set_robots(TimeNs trajectory_start, std::span<const PlannedTrajectory> others);

  std::size_t num_robots() const { return count_; }
  TimeNs trajectory_start() const { return trajectory_start_; }
  const InterRobotTermOptions& options() const { return options_; }

  double evaluate(const SampleState& state, SampleGradient& gradient) const override;

 private:
  InterRobotTermOptions options_;
  Eigen::Vector2d e_sq_;  // diagonal of E^2 = (1, b^2)
  TimeNs trajectory_start_ = 0;
  std::vector<TimedTrajectory> others_;  // the first count_ are in use
  std::vector<double> thresholds_;       // others_[l]'s (d_thr_wmr + room)
  std::size_t count_ = 0;
};

// ---------------------------------------------------------------------------------------------
// P_dyn. With v = p', a = p'',
//
//   g = weight * (h(|v|; max_speed) + h(|a|; max_acceleration) + h(|kappa|; max_curvature)),
//   h for limits: phi(max(x^2 - R^2, 0) / R^2) (see the top of this file),
//   kappa = a^T M v / (|v|^2 + eps^2)^{3/2} = (v x a) / (|v|^2 + eps^2)^{3/2},
//
// (each violation cubed as in eq. equ-p-obs). eps = curvature_speed_epsilon regularises the
// paper's kappa = (v x a) / |v|^3 at standstill: kappa is then defined and smooth everywhere
// (0 at v = 0), and a sideways acceleration at low speed is still penalised strongly (a
// wheeled robot with Ackermann steering cannot do it). For |v| >> eps it is the paper's
// curvature; it underestimates |kappa| by the factor (1 + eps^2 / |v|^2)^{-3/2} (0.89 at
// |v| = 0.2 m/s with the default eps; set eps = 0 for the exact curvature, then the curvature
// penalty is skipped at v = 0 exactly). Gradient: v and a.
struct DynamicsTermOptions {
  double weight = 1000.0;                 // lambda_dyn (weights.dyn), finite >= 0
  double max_speed = 1.0;                 // vehicle limits.max_speed v_max [m/s], finite > 0
  double max_acceleration = 2.0;          // vehicle limits.max_acceleration a_max [m/s^2], > 0
  double max_curvature = 3.6421;          // VehicleConfig::max_curvature() kappa_max [1/m], > 0;
                                          //   default tan(0.5) / 0.15
  double curvature_speed_epsilon = 0.05;  // eps [m/s], finite >= 0; default 0.05
};

class DynamicsTerm final : public SampledTerm {
 public:
  explicit DynamicsTerm(const DynamicsTermOptions& options = {});

  const DynamicsTermOptions& options() const { return options_; }

  double evaluate(const SampleState& state, SampleGradient& gradient) const override;

 private:
  DynamicsTermOptions options_;
};

// ---------------------------------------------------------------------------------------------
// P_form. The positions matrix at sample tau has the ego position p in column ego_index and the
// other robots' positions p_u(trajectory_start + tau) in the others; with f = f_e(positions)
// (formation::FormationError, built once from the desired positions),
//
//   g = weight * f / (1 + f / f_max)        (g = weight * f, the paper's, when f_max = inf)
//
// a smooth saturation (DESIGN.md: one stuck robot must not make the others' cost explode): it is
// ~ weight * f for f << f_max, and its slope decays as (1 + f / f_max)^{-2}, so g < weight *
// f_max. Gradient: p (column ego_index of df_e/dpositions) and tau (the other columns dotted with
// the other robots' velocities). The term is 0 (not ready) until every other column has a
// trajectory.
struct FormationTermOptions {
  double weight = 100.0;                         // lambda_form (weights.form), finite >= 0
  formation::FormationErrorOptions formation{};  // formation.laplacian and formation.a
  // Saturation level of f_e, > 0 (may be +inf: the paper's unbounded g = weight * f_e).
  // Default 1.0. For scale (normalised Laplacian, four robots on a 1 m square, one robot off its
  // place diagonally): 0.33 m gives f_e = 0.07 (g is 0.93 of the paper's), 1 m 0.28, 100 m 1.19;
  // the normalised f_e is bounded by itself, the plain one grows as distance^4 and is the case
  // the bound is for.
  double f_max = 1.0;
};

class FormationTerm final : public SampledTerm {
 public:
  // `desired_positions`: one column per robot (2 x N, N >= 1), e.g. the slot offsets; `ego_index`
  // in [0, N) is the ego robot's column. Throws std::invalid_argument on bad input (see
  // FormationError) or options.
  FormationTerm(const formation::PositionsRef& desired_positions, int ego_index,
                const FormationTermOptions& options = {});

  // Forgets the other robots and sets the ego trajectory's absolute start time (tau = 0).
  void reset(TimeNs trajectory_start);
  // Sets the trajectory of the robot in `column` (!= ego_index, in [0, N)). Returns false (and
  // leaves that column unset) if the column is out of range or the ego's, or the trajectory is
  // invalid (see TimedTrajectory::assign).
  bool set_robot(int column, const PlannedTrajectory& trajectory);
  // True when every column other than ego_index has a trajectory.
  bool ready() const;

  int num_robots() const { return error_.num_robots(); }
  int ego_index() const { return ego_; }
  const FormationTermOptions& options() const { return options_; }

  // 0 and no gradient while !ready().
  double evaluate(const SampleState& state, SampleGradient& gradient) const override;

 private:
  FormationTermOptions options_;
  formation::FormationError error_;
  int ego_;
  TimeNs trajectory_start_ = 0;
  std::vector<TimedTrajectory> robots_;  // one per column (the ego's unused)
  std::vector<bool> set_;                // whether column u has a trajectory
  // Workspace, sized at construction.
  mutable formation::Positions positions_;
  mutable formation::Positions velocities_;
  mutable formation::Positions gradient_;
};

}  // namespace react::planning
