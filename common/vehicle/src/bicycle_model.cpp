#include "react/vehicle/bicycle_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "errors.hpp"
#include "lag.hpp"

namespace react::vehicle {
namespace {

// (x, y, theta).
using Pose3 = Eigen::Vector3d;

Pose3 pose_rate(const Pose3& pose, double speed, double steering, double wheelbase) {
  return {speed * std::cos(pose.z()), speed * std::sin(pose.z()),
          speed * std::tan(steering) / wheelbase};
}

}  // namespace

VehicleState from_robot_state(const RobotState& state) {
  VehicleState out;
  out.pose = state.pose;
  out.speed = state.speed;
  out.steering = state.steering;
  out.acceleration = state.acceleration;
  return out;
}

void assign_to(const VehicleState& state, RobotState& out) {
  out.pose = state.pose;
  out.speed = state.speed;
  out.steering = state.steering;
  out.acceleration = state.acceleration;
}

react::Result<BicycleModel> BicycleModel::create(const VehicleOptions& vehicle,
                                                 const IntegrationOptions& integration) {
  if (auto valid = validate(vehicle); !valid) return valid.error();
  if (!std::isfinite(integration.max_substep_s) ||
      integration.max_substep_s < IntegrationOptions::kMinSubstep) {
    return detail::invalid("IntegrationOptions.max_substep_s", "must be finite and >= 1e-6 s",
                           integration.max_substep_s);
  }
  return BicycleModel(vehicle, integration);
}

react::Result<VehicleState> BicycleModel::step(const VehicleState& state,
                                               const VehicleCommand& command, double dt) const {
  if (!std::isfinite(dt) || dt <= 0.0 || dt > kMaxStep) {
    return detail::invalid("BicycleModel::step: dt", "must be in (0, 10] s", dt);
  }
  if (!state.pose.position.allFinite() || !std::isfinite(state.pose.heading) ||
      !std::isfinite(state.speed) || !std::isfinite(state.steering)) {
    return react::Error{"vehicle: BicycleModel::step: the state must be finite"};
  }
  const VehicleOptions& o = vehicle_;
  const double v0 = std::clamp(state.speed, -o.max_speed, o.max_speed);
  const double delta0 = std::clamp(state.steering, -o.max_steering_angle, o.max_steering_angle);

  double speed_target = std::isfinite(command.speed) ? command.speed : 0.0;
  double speed_tau = o.speed_time_constant;
  if (command.emergency_stop) {
    speed_target = 0.0;
    speed_tau = 0.0;  // straight to the acceleration limit
  }
  speed_target = std::clamp(speed_target, -o.max_speed, o.max_speed);
  const double steering_target =
      std::isfinite(command.steering)
          ? std::clamp(command.steering, -o.max_steering_angle, o.max_steering_angle)
          : delta0;

  const detail::LagResponse speed(v0, speed_target, speed_tau, o.max_acceleration);
  const detail::LagResponse steering(delta0, steering_target, o.steering_time_constant,
                                     o.max_steering_rate);

  // Sub-interval boundaries: the ramp ends inside (0, dt), where the inputs' slope jumps, so
  // that RK4 only ever sees smooth inputs.
  std::array<double, 3> breaks = {speed.ramp_end(), steering.ramp_end(), dt};
  std::sort(breaks.begin(), breaks.end());

  Pose3 pose(state.pose.position.x(), state.pose.position.y(), state.pose.heading);
  const auto rate = [&](double s, const Pose3& p) {
    return pose_rate(p, speed.value(s), steering.value(s), o.wheelbase);
  };
  double s = 0.0;
  for (const double end : breaks) {
    if (end <= s || end > dt) continue;
    const double span = end - s;
    const int count = std::max(1, static_cast<int>(std::ceil(span / integration_.max_substep_s)));
    const double h = span / count;
    for (int k = 0; k < count; ++k) {
      const double a = s + h * k;
      const Pose3 k1 = rate(a, pose);
      const Pose3 k2 = rate(a + 0.5 * h, pose + 0.5 * h * k1);
      const Pose3 k3 = rate(a + 0.5 * h, pose + 0.5 * h * k2);
      const Pose3 k4 = rate(a + h, pose + h * k3);
      pose += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    s = end;
  }

  VehicleState next;
  next.pose.position = pose.head<2>();
  next.pose.heading = std::remainder(pose.z(), 2.0 * std::numbers::pi);
  next.speed = speed.value(dt);
  next.steering = steering.value(dt);
  next.acceleration = speed.rate(dt);
  return next;
}

}  // namespace react::vehicle
