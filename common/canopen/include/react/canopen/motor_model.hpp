#pragma once

// The motion of a virtual drive's motor in its own units (counts, counts/s): a profile
// generator that ramps the demand as CiA 402's profile modes do, followed by a first-order lag
// with time constant tau for the motor and its control loop. Pure; the virtual drive steps it.
//
// - Velocity loop (profile velocity mode): the demand velocity w ramps toward the target with
//   the profile acceleration (speeding up) or deceleration (slowing down); the motor's velocity
//   follows tau dv/dt = w - v.
// - Position loop (profile position mode): the demand position moves toward the target on a
//   trapezoidal profile (profile velocity, acceleration, deceleration); the motor's position
//   follows tau dp/dt = p_demand - p.
namespace react::canopen {

struct MotorRamps {
  double max_velocity = 0.0;  // |demand velocity| limit [counts/s], > 0
  double acceleration = 0.0;  // [counts/s^2], > 0
  double deceleration = 0.0;  // [counts/s^2], > 0
};

class MotorModel {
 public:
  enum class Loop { kVelocity, kPosition };

  // tau >= 0 (0: the motor follows the demand exactly).
  MotorModel(Loop loop, double time_constant, double position = 0.0);

  // Follow `target` (velocity or position, by the loop) for dt seconds.
  void track(double target, const MotorRamps& ramps, double dt);
  // Bring the demand velocity to zero with `deceleration` (quick stop, fault reaction, halt).
  void ramp_to_stop(double deceleration, double dt);
  // Power stage off: no demand; a velocity loop coasts down with tau, a position loop holds
  // where it is.
  void coast(double dt);

  double position() const { return position_; }
  double velocity() const { return velocity_; }
  double demand_velocity() const { return demand_velocity_; }
  double demand_position() const { return demand_position_; }
  Loop loop() const { return loop_; }

  // The demand is at rest and the motor's velocity is below `threshold` [counts/s].
  bool at_rest(double threshold) const;

 private:
  void follow(double dt);

  Loop loop_;
  double tau_;
  double position_;
  double velocity_ = 0.0;
  double demand_position_;
  double demand_velocity_ = 0.0;
};

}  // namespace react::canopen
