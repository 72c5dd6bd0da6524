#pragma once

#include <cmath>
#include <numbers>

#include "react/core/trajectory.hpp"
#include "react/trajectory/minco.hpp"

// Reference trajectories for the tracking tests, made with the planner's own representation (a
// MINCO, paper Sec. IV-A) so the controller sees what it will see from JSTP.
namespace react::vehicle::testing {

// A MINCO through y = amplitude sin(2 pi x / wavelength) for x in [0, periods * wavelength],
// 8 pieces per period, each timed by its chord length at `speed`; starts and ends on the sine's
// tangent at `speed` (ends at rest if `stop`), zero acceleration (inflection points).
inline PlannedTrajectory sine_reference(double amplitude, double wavelength, int periods,
                                        double speed, bool stop = false) {
  const int pieces = 8 * periods;
  const double k = 2.0 * std::numbers::pi / wavelength;
  const auto point = [&](double x) { return Eigen::Vector2d(x, amplitude * std::sin(k * x)); };
  // Arc length between two abscissae by Simpson's rule on sqrt(1 + y'^2).
  const auto arc = [&](double x0, double x1) {
    const int n = 64;
    double sum = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double x = x0 + (x1 - x0) * i / n;
      const double slope = amplitude * k * std::cos(k * x);
      const double weight = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
      sum += weight * std::sqrt(1.0 + slope * slope);
    }
    return sum * (x1 - x0) / (3.0 * n);
  };
  const double step = wavelength / 8.0;
  const Eigen::Vector2d tangent = Eigen::Vector2d(1.0, amplitude * k).normalized();
  react::trajectory::BoundaryState head = react::trajectory::BoundaryState::Zero();
  head.col(0) = point(0.0);
  head.col(1) = speed * tangent;
  react::trajectory::BoundaryState tail = react::trajectory::BoundaryState::Zero();
  tail.col(0) = point(pieces * step);
  tail.col(1) = stop ? Eigen::Vector2d::Zero() : Eigen::Vector2d(speed * tangent);
  Eigen::Matrix2Xd q(2, pieces - 1);
  Eigen::VectorXd durations(pieces);
  for (int i = 0; i < pieces; ++i) {
    if (i + 1 < pieces) q.col(i) = point((i + 1) * step);
    durations(i) = arc(i * step, (i + 1) * step) / speed;
  }
  if (stop) durations(pieces - 1) *= 2.0;  // time to brake on the last piece
  react::trajectory::MincoS3 minco;
  (void)minco.reset(head, tail, pieces);
  (void)minco.generate(q, durations);
  PlannedTrajectory trajectory;
  trajectory.pieces = minco.to_pieces();
  return trajectory;
}

}  // namespace react::vehicle::testing
