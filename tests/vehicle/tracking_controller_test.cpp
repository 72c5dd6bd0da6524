#include "react/vehicle/tracking_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "react/trajectory/minco.hpp"
#include "react/vehicle/bicycle_model.hpp"
#include "references.hpp"

namespace react::vehicle {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr TimeNs kControlPeriod = 20'000'000;  // 50 Hz (DESIGN.md)

struct RunStats {
  double lateral_rms = 0.0;       // perpendicular to the reference's direction of travel [m]
  double lateral_max = 0.0;       // [m]
  double longitudinal_rms = 0.0;  // along it [m]
  double final_lateral = 0.0;
  double final_longitudinal = 0.0;
  double final_heading = 0.0;
  double final_speed = 0.0;
  bool commands_within_limits = true;
  int samples = 0;
};

// Closed loop in simulated time: the controller at 50 Hz, the bicycle model with actuator lag
// between its updates (zero-order hold). The errors are measured from the ground truth, not from
// the controller's own report; samples before `measure_from` are not counted.
RunStats simulate(TrackingController& controller, const BicycleModel& model,
                  const PlannedTrajectory& reference, VehicleState state, TimeNs until,
                  TimeNs measure_from = 0) {
  RunStats stats;
  const VehicleOptions& vehicle = model.options();
  double lateral_sq = 0.0, longitudinal_sq = 0.0;
  double last_heading = state.pose.heading;
  for (TimeNs t = reference.start_time; t <= until; t += kControlPeriod) {
    // Ground-truth errors of the robot against the reference at the same time.
    const Eigen::Vector2d p = reference.position_at(t);
    const Eigen::Vector2d v = reference.velocity_at(t);
    if (v.norm() > 1e-3) last_heading = std::atan2(v.y(), v.x());
    const Eigen::Vector2d along(std::cos(last_heading), std::sin(last_heading));
    const Eigen::Vector2d normal(-along.y(), along.x());
    const Eigen::Vector2d d = state.pose.position - p;
    const double lateral = normal.dot(d);
    const double longitudinal = along.dot(d);
    if (t >= measure_from) {
      lateral_sq += lateral * lateral;
      longitudinal_sq += longitudinal * longitudinal;
      stats.lateral_max = std::max(stats.lateral_max, std::abs(lateral));
      ++stats.samples;
    }
    stats.final_lateral = lateral;
    stats.final_longitudinal = longitudinal;
    stats.final_heading = std::remainder(state.pose.heading - last_heading, 2.0 * std::numbers::pi);
    stats.final_speed = state.speed;

    const TrackingOutput out = controller.update(state, reference, t);
    EXPECT_EQ(out.status, TrackingStatus::kTracking);
    const VehicleCommand& c = out.command;
    if (!(c.speed >= 0.0 && c.speed <= vehicle.max_speed &&
          std::abs(c.steering) <= vehicle.max_steering_angle)) {
      stats.commands_within_limits = false;
    }
    state = *model.step(state, c, to_seconds(kControlPeriod));
  }
  stats.lateral_rms = std::sqrt(lateral_sq / stats.samples);
  stats.longitudinal_rms = std::sqrt(longitudinal_sq / stats.samples);
  return stats;
}

VehicleState start_of(const PlannedTrajectory& reference) {
  VehicleState state;
  state.pose.position = reference.position_at(reference.start_time);
  const Eigen::Vector2d v = reference.velocity_at(reference.start_time);
  state.pose.heading = std::atan2(v.y(), v.x());
  state.speed = v.norm();
  return state;
}

TrackingController controller(const TrackingOptions& options = {}) {
  auto created = TrackingController::create(VehicleOptions{}, options);
  EXPECT_TRUE(created.ok());
  return *created;
}

// The paper's robot (L = 0.15 m, vehicle.yaml limits and lags) on a sine of 0.25 m amplitude and
// 2.5 m wavelength (curvature up to 1.6 1/m, steering up to 0.23 rad) at 0.5 m/s, three periods.
TEST(TrackingController, CurvyReferenceAtHalfAMetrePerSecond) {
  const PlannedTrajectory reference = testing::sine_reference(0.25, 2.5, 3, 0.5);
  // It is the reference the issue asks for: about 0.5 m/s, and curvy.
  double min_speed = kInf, max_speed = 0.0, max_curvature = 0.0, max_steering = 0.0;
  for (TimeNs t = 0; t < reference.end_time(); t += kControlPeriod) {
    const FlatState r = *flat_state(*flat_outputs_at(reference, t), 0.0);
    min_speed = std::min(min_speed, r.speed);
    max_speed = std::max(max_speed, r.speed);
    max_curvature = std::max(max_curvature, std::abs(r.curvature));
    max_steering = std::max(max_steering, std::abs(r.steering));
  }
  std::printf("reference: speed %.3f..%.3f m/s, |kappa| <= %.3f 1/m, |delta| <= %.3f rad\n",
              min_speed, max_speed, max_curvature, max_steering);
  EXPECT_GT(min_speed, 0.45);
  EXPECT_LT(max_speed, 0.55);
  EXPECT_GT(max_curvature, 1.4);

  TrackingController tracker = controller();
  const BicycleModel model = *BicycleModel::create(VehicleOptions{});
  const RunStats stats =
      simulate(tracker, model, reference, start_of(reference), reference.end_time());
  std::printf("lateral RMS %.5f m, max %.5f m, longitudinal RMS %.5f m over %d samples\n",
              stats.lateral_rms, stats.lateral_max, stats.longitudinal_rms, stats.samples);
  EXPECT_GT(stats.samples, 700);        // ~17 s at 50 Hz
  EXPECT_LE(stats.lateral_rms, 0.02);   // the requirement
  EXPECT_LE(stats.lateral_rms, 0.002);  // what this law achieves (measured ~0.5 mm)
  EXPECT_LE(stats.lateral_max, 0.005);
  EXPECT_LE(stats.longitudinal_rms, 0.005);
  EXPECT_TRUE(stats.commands_within_limits);
}

// Without the lag inversion the steering trails the curvature: the feedforward is what keeps
// the error small, not high gains.
TEST(TrackingController, LagCompensationReducesTheLateralError) {
  const PlannedTrajectory reference = testing::sine_reference(0.25, 2.5, 3, 0.5);
  const BicycleModel model = *BicycleModel::create(VehicleOptions{});
  TrackingController with = controller();
  TrackingOptions off;
  off.compensate_lag = false;
  TrackingController without = controller(off);
  const RunStats a = simulate(with, model, reference, start_of(reference), reference.end_time());
  const RunStats b = simulate(without, model, reference, start_of(reference), reference.end_time());
  std::printf("lateral RMS with lag compensation %.5f m, without %.5f m\n", a.lateral_rms,
              b.lateral_rms);
  EXPECT_LT(a.lateral_rms, 0.5 * b.lateral_rms);
  EXPECT_LT(a.longitudinal_rms, b.longitudinal_rms);
}

// The feedback, not only the feedforward: the plant's actuators are twice as slow as the
// controller assumes and its wheelbase 10 % longer.
TEST(TrackingController, ToleratesAMismatchedVehicle) {
  const PlannedTrajectory reference = testing::sine_reference(0.25, 2.5, 3, 0.5);
  VehicleOptions plant;
  plant.wheelbase = 0.165;
  plant.speed_time_constant = 0.2;
  plant.steering_time_constant = 0.1;
  const BicycleModel model = *BicycleModel::create(plant);
  TrackingController tracker = controller();  // believes vehicle.yaml's defaults
  const RunStats stats =
      simulate(tracker, model, reference, start_of(reference), reference.end_time());
  std::printf("mismatched plant: lateral RMS %.5f m, max %.5f m, longitudinal RMS %.5f m\n",
              stats.lateral_rms, stats.lateral_max, stats.longitudinal_rms);
  EXPECT_LE(stats.lateral_rms, 0.01);
  EXPECT_LE(stats.longitudinal_rms, 0.02);
}

TEST(TrackingController, ConvergesFromAnInitialOffset) {
  const PlannedTrajectory reference = testing::sine_reference(0.25, 2.5, 3, 0.5);
  const BicycleModel model = *BicycleModel::create(VehicleOptions{});
  for (const double side : {1.0, -1.0}) {
    VehicleState state = start_of(reference);
    // 10 cm beside, 5 cm behind, 0.2 rad off, at rest.
    const double h = state.pose.heading;
    const Eigen::Vector2d along(std::cos(h), std::sin(h));
    const Eigen::Vector2d normal(-along.y(), along.x());
    state.pose.position += side * 0.10 * normal - 0.05 * along;
    state.pose.heading += side * 0.2;
    state.speed = 0.0;
    TrackingController tracker = controller();
    // After 4 s (2 m, ten lateral decay lengths) the errors are gone.
    const TimeNs settle = reference.start_time + from_seconds(4.0);
    const RunStats transient = simulate(tracker, model, reference, state, settle);
    EXPECT_LT(std::abs(transient.final_lateral), 0.005) << side;
    EXPECT_LT(std::abs(transient.final_longitudinal), 0.01) << side;
    EXPECT_LT(std::abs(transient.final_heading), 0.02) << side;
    EXPECT_LE(transient.lateral_max, 0.11) << side;  // no overshoot beyond the start
    EXPECT_TRUE(transient.commands_within_limits);
    // And it stays on the reference for the rest of it.
    TrackingController again = controller();
    const RunStats rest = simulate(again, model, reference, state, reference.end_time(), settle);
    EXPECT_LT(rest.lateral_rms, 0.002) << side;
  }
}

TEST(TrackingController, StopsAtTheEndOfATrajectoryThatEndsAtRest) {
  const PlannedTrajectory reference = testing::sine_reference(0.25, 2.5, 1, 0.5, true);
  TrackingController tracker = controller();
  const BicycleModel model = *BicycleModel::create(VehicleOptions{});
  const RunStats stats = simulate(tracker, model, reference, start_of(reference),
                                  reference.end_time() + from_seconds(3.0));
  EXPECT_LT(std::abs(stats.final_longitudinal), 0.01);
  EXPECT_LT(std::abs(stats.final_lateral), 0.01);
  EXPECT_LT(std::abs(stats.final_speed), 0.01);
}

// Leaving rest while turning, the reviewer's case: 0.5 m/s^2 forward and 0.2 m/s^3 of lateral jerk
// for 1 s (kappa_r = 20 1/m and delta_r' = -15 rad/s just above min_speed), then a quintic on to
// 0.5 m/s. Before, the steering command jumped from straight to full lock (0.5 rad) in one period;
// now it never changes by more than the drive's rate limit allows per period (0.06 rad) plus
// 0.01 rad, and the tracking meets the sine test's bounds.
TEST(TrackingController, StartingFromRestInATurnRampsTheSteeringCommand) {
  QuinticPiece start;
  start.duration = 1.0;
  start.coefficients(0, 2) = 0.25;        // x = 0.5 t^2 / 2
  start.coefficients(1, 3) = 0.2 / 6.0;   // y = 0.2 t^3 / 6
  react::trajectory::BoundaryState head;  // the end of `start`
  head.col(0) = Eigen::Vector2d(0.25, 0.2 / 6.0);
  head.col(1) = Eigen::Vector2d(0.5, 0.1);
  head.col(2) = Eigen::Vector2d(0.5, 0.2);
  react::trajectory::BoundaryState tail = react::trajectory::BoundaryState::Zero();
  tail.col(0) = Eigen::Vector2d(1.7, 0.5);
  tail.col(1) = 0.5 * Eigen::Vector2d(std::cos(0.3), std::sin(0.3));
  react::trajectory::MincoS3 minco;
  ASSERT_TRUE(minco.reset(head, tail, 1).ok());
  Eigen::VectorXd duration(1);
  duration << 3.0;
  ASSERT_TRUE(minco.generate(Eigen::Matrix2Xd(2, 0), duration).ok());
  PlannedTrajectory reference;
  reference.pieces = {start, minco.to_pieces()[0]};

  const VehicleOptions vehicle;
  const BicycleModel model = *BicycleModel::create(vehicle);
  for (const bool fade : {true, false}) {
    TrackingOptions options;
    if (!fade) options.feedforward_blend_speed = 0.0;  // the curvature clamp alone
    TrackingController tracker = controller(options);
    VehicleState state;  // at rest at the start, heading along the reference's acceleration
    double max_jump = 0.0, previous = 0.0, lateral_sq = 0.0, lateral_max = 0.0;
    int samples = 0;
    for (TimeNs t = 0; t <= reference.end_time(); t += kControlPeriod) {
      const Eigen::Vector2d v = reference.velocity_at(t);
      if (v.norm() > 1e-3) {
        const Eigen::Vector2d normal = Eigen::Vector2d(-v.y(), v.x()).normalized();
        const double lateral = normal.dot(state.pose.position - reference.position_at(t));
        lateral_sq += lateral * lateral;
        lateral_max = std::max(lateral_max, std::abs(lateral));
        ++samples;
      }
      const TrackingOutput out = tracker.update(state, reference, t);
      ASSERT_EQ(out.status, TrackingStatus::kTracking);
      max_jump = std::max(max_jump, std::abs(out.command.steering - previous));
      previous = out.command.steering;
      state = *model.step(state, out.command, to_seconds(kControlPeriod));
    }
    const double lateral_rms = std::sqrt(lateral_sq / samples);
    std::printf(
        "start in a turn, %s: largest steering command step %.4f rad, lateral RMS %.5f m, "
        "max %.5f m\n",
        fade ? "faded" : "not faded", max_jump, lateral_rms, lateral_max);
    if (fade) {
      EXPECT_LE(max_jump, vehicle.max_steering_rate * to_seconds(kControlPeriod) + 0.01);
      EXPECT_LE(lateral_rms, 0.002);
      EXPECT_LE(lateral_max, 0.005);
    } else {
      EXPECT_GT(max_jump, 0.2);  // the fade is what smooths the start
    }
  }
}

TEST(TrackingController, FeedforwardFade) {
  EXPECT_EQ(feedforward_fade(0.0, 0.1), 0.0);
  EXPECT_NEAR(feedforward_fade(0.1, 0.1), 1.0 - std::exp(-1.0), 1e-15);
  EXPECT_NEAR(feedforward_fade(0.01, 0.1), 0.01, 1e-4);  // starts as (v / v_blend)^2
  EXPECT_GT(feedforward_fade(0.3, 0.1), 1.0 - 2e-4);     // 1 from 3 v_blend on
  EXPECT_EQ(feedforward_fade(1.0, 0.1), 1.0);
  EXPECT_EQ(feedforward_fade(0.0, 0.0), 1.0);  // no fade
}

TEST(TrackingController, FeedforwardAloneOnAPerfectStartGivesTheFlatInputs) {
  // On the reference, zero errors: the command is the flat state plus the lag inversion, the
  // steering terms faded in with the reference speed (1 - 1e-11 at 0.5 m/s).
  const PlannedTrajectory reference = testing::sine_reference(0.25, 2.5, 1, 0.5);
  const TimeNs t = from_seconds(1.3);
  const FlatOutputs outputs = *flat_outputs_at(reference, t);
  const FlatState flat = *flat_state(outputs, 0.0);
  VehicleState state;
  state.pose.position = flat.position;
  state.pose.heading = flat.heading;
  TrackingController tracker = controller();
  const TrackingOutput out = tracker.update(state, reference, t);
  EXPECT_NEAR(out.longitudinal_error, 0.0, 1e-12);
  EXPECT_NEAR(out.lateral_error, 0.0, 1e-12);
  EXPECT_NEAR(out.heading_error, 0.0, 1e-12);
  const VehicleOptions vehicle;
  EXPECT_NEAR(out.command.speed, flat.speed + vehicle.speed_time_constant * flat.acceleration,
              1e-12);
  const double w = feedforward_fade(flat.speed, TrackingOptions{}.feedforward_blend_speed);
  EXPECT_GT(w, 1.0 - 1e-10);
  EXPECT_NEAR(out.command.steering,
              std::atan(w * flat.curvature * vehicle.wheelbase) +
                  w * vehicle.steering_time_constant * flat.steering_rate,
              1e-12);
  EXPECT_FALSE(out.command.emergency_stop);
}

TEST(TrackingController, FeedbackSignsTurnTowardsTheReference) {
  TrackingController tracker = controller();
  FlatOutputs reference;
  reference.position = {1.0, 0.1};  // ahead and to the left
  reference.velocity = {0.5, 0.0};
  const TrackingOutput out = tracker.update(VehicleState{}, reference);
  EXPECT_GT(out.longitudinal_error, 0.0);
  EXPECT_GT(out.lateral_error, 0.0);
  EXPECT_GT(out.command.speed, 0.5);
  EXPECT_GT(out.command.steering, 0.0);
  // Ahead of the reference: wait for it (never reverse).
  reference.position = {-0.5, 0.0};
  EXPECT_EQ(tracker.update(VehicleState{}, reference).command.speed, 0.0);
  // Far off: the command saturates at the limits, it does not exceed them.
  reference.position = {10.0, 10.0};
  const TrackingOutput far = tracker.update(VehicleState{}, reference);
  EXPECT_EQ(far.command.speed, 1.0);
  EXPECT_EQ(far.command.steering, 0.5);
}

// Reversing (tracking_controller.hpp, "Reversing"): the sine reference mirrored (x -> -x) runs
// towards -x; the robot faces +x, so it backs along it, from rest, 5 cm beside and 0.1 rad off.
// With the heading gain's forward sign the lateral error would grow; with the flipped one it
// decays, and the speed command stays within [-max_reverse_speed, 0].
TEST(TrackingController, BacksAlongAReferenceThatRunsBehindIt) {
  PlannedTrajectory reference = testing::sine_reference(0.1, 2.5, 1, 0.2);
  for (QuinticPiece& piece : reference.pieces) piece.coefficients.row(0) *= -1.0;
  const BicycleModel model = *BicycleModel::create(VehicleOptions{});
  TrackingController tracker = controller();
  VehicleState state;
  const Eigen::Vector2d v0 = reference.velocity_at(reference.start_time);
  state.pose.heading = std::atan2(-v0.y(), -v0.x()) + 0.1;  // facing away from p'
  const Eigen::Vector2d normal(-std::sin(state.pose.heading), std::cos(state.pose.heading));
  state.pose.position = reference.position_at(reference.start_time) + 0.05 * normal;
  double lateral_max = 0.0;
  double final_lateral = 0.0;
  double final_distance = 0.0;
  const TimeNs end = reference.end_time();
  for (TimeNs t = reference.start_time; t <= end; t += kControlPeriod) {
    const Eigen::Vector2d p = reference.position_at(t);
    const Eigen::Vector2d v = reference.velocity_at(t).normalized();
    const Eigen::Vector2d d = state.pose.position - p;
    final_lateral = v.x() * d.y() - v.y() * d.x();
    final_distance = d.norm();
    if (t > reference.start_time + from_seconds(2.0)) {
      lateral_max = std::max(lateral_max, std::abs(final_lateral));
    }
    const TrackingOutput out = tracker.update(state, reference, t);
    ASSERT_EQ(out.status, TrackingStatus::kTracking);
    EXPECT_GE(out.command.speed, -tracker.options().max_reverse_speed);
    EXPECT_LE(out.command.speed, 0.0);
    EXPECT_TRUE(out.reference.reverse);
    state = *model.step(state, out.command, to_seconds(kControlPeriod));
  }
  EXPECT_LT(lateral_max, 0.03);  // decaying from 5 cm after the first 0.4 m
  EXPECT_LT(std::abs(final_lateral), 0.005);
  EXPECT_LT(final_distance, 0.02);
  EXPECT_LT(state.speed, 0.0);

  // max_reverse_speed = 0: never reverse (the command stops at 0).
  TrackingOptions forward_only;
  forward_only.max_reverse_speed = 0.0;
  TrackingController never = controller(forward_only);
  VehicleState facing;
  facing.pose.heading = state.pose.heading;
  facing.pose.position = reference.position_at(reference.start_time);
  EXPECT_EQ(never.update(facing, reference, reference.start_time + from_seconds(1.0)).command.speed,
            0.0);
}

// A replanned start from rest (Monte Carlo field seed 816810478): the reference creeps just above
// min_speed while its velocity turns from backing up half a turn round to straight ahead, the
// robot standing, facing ahead. Then it drives off ahead: the robot drives forwards after it. With
// the direction taken from the held reference heading, that heading had turned round with the
// creeping velocity, and the reference ahead was taken for one backing up: the command stayed at
// or below 0 and the robot never moved off.
TEST(TrackingController, AReferenceTurningAtACrawlDoesNotTurnTheRobotsDirection) {
  TrackingController tracker = controller();
  VehicleState state;  // at the origin, facing +x, at rest
  FlatOutputs reference;
  constexpr double kCrawl = 0.02;  // just above min_speed (0.01)
  for (int k = 0; k <= 36; ++k) {  // p' from pointing backwards (-x) round to +x
    const double angle = std::numbers::pi * (1.0 - k / 36.0);
    reference.velocity = kCrawl * Eigen::Vector2d(std::cos(angle), -std::sin(angle));
    tracker.update(state, reference);
  }
  reference.position = {0.2, 0.0};
  reference.velocity = {0.3, 0.0};
  const TrackingOutput ahead = tracker.update(state, reference);
  EXPECT_FALSE(ahead.reference.reverse);
  EXPECT_NEAR(ahead.reference.heading, 0.0, 1e-12);
  EXPECT_GT(ahead.command.speed, 0.3);
  // Just past 90 degrees off the robot's heading the direction stays (no flip every period);
  // well past, it backs up.
  const double near = std::numbers::pi / 2 + 0.1;
  reference.velocity = 0.3 * Eigen::Vector2d(std::cos(near), std::sin(near));
  EXPECT_FALSE(tracker.update(state, reference).reference.reverse);
  reference.velocity = {-0.3, 0.05};
  EXPECT_TRUE(tracker.update(state, reference).reference.reverse);
}

TEST(TrackingController, HoldsTheLastHeadingWhenTheReferenceStops) {
  TrackingController tracker = controller();
  VehicleState state;
  state.pose.heading = 0.3;
  FlatOutputs reference;
  reference.position = {0.0, 0.0};
  reference.velocity = {0.0, 0.5};  // heading pi/2
  EXPECT_NEAR(tracker.update(state, reference).reference.heading, std::numbers::pi / 2, 1e-12);
  reference.velocity = {0.0, 0.0};  // at rest: pi/2 is held, not the robot's 0.3
  const TrackingOutput stopped = tracker.update(state, reference);
  EXPECT_FALSE(stopped.reference.heading_defined);
  EXPECT_NEAR(stopped.reference.heading, std::numbers::pi / 2, 1e-12);
  EXPECT_EQ(stopped.reference.curvature, 0.0);
  EXPECT_TRUE(std::isfinite(stopped.command.steering));
  tracker.reset();  // then the robot's own heading
  EXPECT_NEAR(tracker.update(state, reference).reference.heading, 0.3, 1e-12);
}

TEST(TrackingController, BadInputNeverGivesANaNCommand) {
  TrackingController tracker = controller();
  const PlannedTrajectory reference = testing::sine_reference(0.25, 2.5, 1, 0.5);
  VehicleState broken;
  broken.pose.position.x() = kNaN;
  const TrackingOutput invalid_state = tracker.update(broken, reference, 0);
  EXPECT_EQ(invalid_state.status, TrackingStatus::kInvalidState);
  EXPECT_TRUE(invalid_state.command.emergency_stop);
  EXPECT_EQ(invalid_state.command.speed, 0.0);
  EXPECT_EQ(invalid_state.command.steering, 0.0);

  VehicleState state;
  state.steering = 0.2;
  const TrackingOutput empty = tracker.update(state, PlannedTrajectory{}, 0);
  EXPECT_EQ(empty.status, TrackingStatus::kInvalidReference);
  EXPECT_EQ(empty.command.speed, 0.0);
  EXPECT_EQ(empty.command.steering, 0.2);  // held
  EXPECT_FALSE(empty.command.emergency_stop);
  PlannedTrajectory nan_reference = reference;
  nan_reference.pieces[0].coefficients(1, 2) = kNaN;
  EXPECT_EQ(tracker.update(state, nan_reference, 0).status, TrackingStatus::kInvalidReference);
  // Finite but absurd: the errors overflow; still a stop, not NaN.
  FlatOutputs far_away;
  far_away.position = {1e308, -1e308};
  far_away.velocity = {0.5, 0.0};
  VehicleState opposite = state;
  opposite.pose.position = {-1e308, 1e308};
  opposite.pose.heading = std::numbers::pi / 2.0;
  const TrackingOutput overflow = tracker.update(opposite, far_away);
  EXPECT_TRUE(std::isfinite(overflow.command.speed) && std::isfinite(overflow.command.steering));
  FlatOutputs inf_reference;
  inf_reference.velocity.x() = kInf;
  const TrackingOutput inf = tracker.update(state, inf_reference);
  EXPECT_EQ(inf.status, TrackingStatus::kInvalidReference);
  EXPECT_TRUE(std::isfinite(inf.command.speed) && std::isfinite(inf.command.steering));
}

TEST(TrackingController, RejectsBadOptions) {
  TrackingOptions bad;
  bad.k_lateral = -1.0;
  EXPECT_FALSE(TrackingController::create(VehicleOptions{}, bad).ok());
  bad = TrackingOptions{};
  bad.k_heading = kNaN;
  EXPECT_FALSE(TrackingController::create(VehicleOptions{}, bad).ok());
  bad = TrackingOptions{};
  bad.min_speed = 0.0;
  EXPECT_FALSE(TrackingController::create(VehicleOptions{}, bad).ok());
  bad = TrackingOptions{};
  bad.feedforward_blend_speed = -0.1;
  EXPECT_FALSE(TrackingController::create(VehicleOptions{}, bad).ok());
  bad = TrackingOptions{};
  bad.max_reverse_speed = -0.1;
  EXPECT_FALSE(TrackingController::create(VehicleOptions{}, bad).ok());
  VehicleOptions vehicle;
  vehicle.max_speed = -1.0;
  EXPECT_FALSE(TrackingController::create(vehicle).ok());
}

}  // namespace
}  // namespace react::vehicle
