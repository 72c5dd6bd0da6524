#include "react/vehicle/footprint.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace react::vehicle {
namespace {

constexpr double kPi = std::numbers::pi;

Pose2 pose(double x, double y, double heading) {
  Pose2 p;
  p.position = {x, y};
  p.heading = heading;
  return p;
}

TEST(Footprint, BoxExtendsFromTheRearOverhangToTheFront) {
  const VehicleOptions vehicle;  // 0.22 x 0.19, rear overhang 0.035
  const OrientedBox box = footprint_at(pose(1.0, 2.0, 0.0), vehicle);
  EXPECT_NEAR(box.center.x(), 1.0 + 0.11 - 0.035, 1e-12);
  EXPECT_NEAR(box.center.y(), 2.0, 1e-12);
  EXPECT_NEAR(signed_distance(box, {1.0 + 0.185 + 0.1, 2.0}), 0.1, 1e-12);    // ahead
  EXPECT_NEAR(signed_distance(box, {1.0 - 0.035 - 0.2, 2.0}), 0.2, 1e-12);    // behind
  EXPECT_NEAR(signed_distance(box, {1.0, 2.0 + 0.095 + 0.05}), 0.05, 1e-12);  // beside
  EXPECT_NEAR(signed_distance(box, {1.0, 2.0}), -0.035, 1e-12);  // inside: nearest side
  // Diagonal from a corner.
  EXPECT_NEAR(signed_distance(box, {1.0 + 0.185 + 0.03, 2.0 + 0.095 + 0.04}), 0.05, 1e-12);
  const OrientedBox grown = footprint_at(pose(1.0, 2.0, 0.0), vehicle, 0.03);
  EXPECT_NEAR(signed_distance(grown, {1.0 + 0.185 + 0.1, 2.0}), 0.07, 1e-12);
}

TEST(Footprint, RotatedBox) {
  const VehicleOptions vehicle;
  const OrientedBox box = footprint_at(pose(0.0, 0.0, kPi / 2.0), vehicle);  // facing +y
  EXPECT_NEAR(signed_distance(box, {0.0, 0.185 + 0.1}), 0.1, 1e-12);
  EXPECT_NEAR(signed_distance(box, {0.095 + 0.2, 0.05}), 0.2, 1e-12);
}

TEST(Footprint, BoxToBoxDistanceSeparationAndPenetration) {
  const VehicleOptions vehicle;
  const OrientedBox a = footprint_at(pose(0.0, 0.0, 0.0), vehicle);
  // Nose to nose, 0.3 m between the fronts.
  const OrientedBox b = footprint_at(pose(0.185 + 0.3 + 0.185, 0.0, kPi), vehicle);
  EXPECT_NEAR(signed_distance(a, b), 0.3, 1e-12);
  EXPECT_NEAR(signed_distance(b, a), 0.3, 1e-12);
  // Side by side, 0.1 m gap.
  const OrientedBox c = footprint_at(pose(0.0, 0.19 + 0.1, 0.0), vehicle);
  EXPECT_NEAR(signed_distance(a, c), 0.1, 1e-12);
  // Rotated 45 degrees, corner towards a's front face.
  OrientedBox d;
  d.center = {0.185 + 0.05 + 0.1 * std::sqrt(2.0), 0.0};
  d.heading = kPi / 4.0;
  d.half_length = 0.1;
  d.half_width = 0.1;
  EXPECT_NEAR(signed_distance(a, d), 0.05, 1e-12);
  // Overlapping by 0.02 along x.
  const OrientedBox e = footprint_at(pose(0.22 - 0.02, 0.0, 0.0), vehicle);
  EXPECT_NEAR(signed_distance(a, e), -0.02, 1e-12);
  // A cross (no corner of either inside the other) still overlaps.
  const OrientedBox f = footprint_at(pose(0.0, 0.0, 0.0), vehicle);
  OrientedBox g = f;
  g.heading = kPi / 2.0;
  EXPECT_LT(signed_distance(f, g), -0.1);
}

}  // namespace
}  // namespace react::vehicle
