#pragma once

#include <cstdint>

#include "react/core/result.hpp"

// From the robot's units (m/s at the wheel, radians of steering angle) to the drives' position
// units (encoder counts; CiA 402's default "increments", the factor group 0x6089.. left at 1)
// and back. Velocities are counts/s, accelerations counts/s^2.
namespace react::canopen {

// The traction drive: motor -> gearbox -> wheel of radius `wheel_radius`.
struct TractionScaling {
  double wheel_radius = 0.03;  // [m], > 0; default 0.03
  double gear_ratio = 10.0;    // motor revolutions per wheel revolution, > 0; default 10
  // Encoder counts per radian of the MOTOR shaft (before the gearbox), > 0. A 4096-count
  // (quadrature-decoded) encoder gives 4096 / (2 pi) = 651.9. Default 1000.
  double counts_per_radian = 1000.0;

  // counts per metre travelled by the wheel: gear_ratio * counts_per_radian / wheel_radius.
  double counts_per_metre() const { return gear_ratio * counts_per_radian / wheel_radius; }
};

// The steering drive, whose position is the steering angle (the wheels', after any linkage).
struct SteeringScaling {
  double counts_per_radian = 10000.0;  // encoder counts per radian of steering angle, > 0
};

Result<bool> validate(const TractionScaling& scaling);
Result<bool> validate(const SteeringScaling& scaling);

// Rounds to the nearest integer and saturates at the i32/u32 range (the objects' types).
std::int32_t to_counts_i32(double counts);
std::uint32_t to_counts_u32(double counts);

// m/s (or m/s^2) at the wheel -> counts/s (counts/s^2) of the motor, and back.
inline double traction_counts(const TractionScaling& s, double metres) {
  return metres * s.counts_per_metre();
}
inline double traction_metres(const TractionScaling& s, double counts) {
  return counts / s.counts_per_metre();
}
// rad (rad/s, rad/s^2) of steering -> counts (counts/s, counts/s^2), and back.
inline double steering_counts(const SteeringScaling& s, double radians) {
  return radians * s.counts_per_radian;
}
inline double steering_radians(const SteeringScaling& s, double counts) {
  return counts / s.counts_per_radian;
}

}  // namespace react::canopen
