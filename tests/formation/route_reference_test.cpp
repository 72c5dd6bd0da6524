#include "react/formation/route_reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace react::formation {
namespace {

constexpr double kEps = 1e-9;

// L-shaped route: 4 m along +x, then 3 m along +y, at 0.5 m/s from t = 10 s.
RouteReference l_route() {
  return RouteReference::create({{0.0, 0.0}, {4.0, 0.0}, {4.0, 3.0}}, 0.5, from_seconds(10.0))
      .value();
}

TEST(RouteReference, PositionsAndHeadingsAlongTheL) {
  const RouteReference route = l_route();
  EXPECT_NEAR(route.length(), 7.0, kEps);
  EXPECT_EQ(route.end_time(), from_seconds(24.0));

  Pose2 p = route.pose_at(from_seconds(10.0));
  EXPECT_NEAR((p.position - Eigen::Vector2d(0.0, 0.0)).norm(), 0.0, kEps);
  EXPECT_NEAR(p.heading, 0.0, kEps);

  p = route.pose_at(from_seconds(14.0));  // s = 2
  EXPECT_NEAR((p.position - Eigen::Vector2d(2.0, 0.0)).norm(), 0.0, kEps);
  EXPECT_NEAR(p.heading, 0.0, kEps);
  EXPECT_NEAR(route.arc_length_at(from_seconds(14.0)), 2.0, kEps);

  p = route.pose_at(from_seconds(18.0));  // s = 4: the corner takes the next segment's heading
  EXPECT_NEAR((p.position - Eigen::Vector2d(4.0, 0.0)).norm(), 0.0, kEps);
  EXPECT_NEAR(p.heading, std::numbers::pi / 2.0, kEps);

  p = route.pose_at(from_seconds(20.0));  // s = 5
  EXPECT_NEAR((p.position - Eigen::Vector2d(4.0, 1.0)).norm(), 0.0, kEps);
  EXPECT_NEAR(p.heading, std::numbers::pi / 2.0, kEps);

  EXPECT_NEAR((route.velocity_at(from_seconds(12.0)) - Eigen::Vector2d(0.5, 0.0)).norm(), 0.0,
              kEps);
  EXPECT_NEAR((route.velocity_at(from_seconds(21.0)) - Eigen::Vector2d(0.0, 0.5)).norm(), 0.0,
              kEps);
  EXPECT_NEAR((route.tangent_at(3.9) - Eigen::Vector2d(1.0, 0.0)).norm(), 0.0, kEps);
  EXPECT_NEAR((route.point_extended(-1.0) - Eigen::Vector2d(-1.0, 0.0)).norm(), 0.0, kEps);
  EXPECT_NEAR((route.point_extended(8.0) - Eigen::Vector2d(4.0, 4.0)).norm(), 0.0, kEps);
}

TEST(RouteReference, ClampsBeforeTheStartAndAtTheEnd) {
  const RouteReference route = l_route();
  EXPECT_EQ(route.arc_length_at(from_seconds(5.0)), 0.0);
  EXPECT_EQ(route.velocity_at(from_seconds(5.0)), Eigen::Vector2d::Zero());
  EXPECT_NEAR(route.arc_length_at(from_seconds(30.0)), 7.0, kEps);
  const Pose2 end = route.pose_at(from_seconds(100.0));
  EXPECT_NEAR((end.position - Eigen::Vector2d(4.0, 3.0)).norm(), 0.0, kEps);
  EXPECT_NEAR(end.heading, std::numbers::pi / 2.0, kEps);
  EXPECT_EQ(route.velocity_at(from_seconds(24.0)), Eigen::Vector2d::Zero());
  EXPECT_EQ(route.velocity_at(from_seconds(30.0)), Eigen::Vector2d::Zero());
  EXPECT_NEAR((route.point_at(-2.0) - Eigen::Vector2d(0.0, 0.0)).norm(), 0.0, kEps);
  EXPECT_NEAR((route.point_at(9.0) - Eigen::Vector2d(4.0, 3.0)).norm(), 0.0, kEps);
}

TEST(RouteReference, ClosestArcLengthInvertsPointAt) {
  const RouteReference route = l_route();
  EXPECT_NEAR(route.closest_arc_length({2.0, -1.0}), 2.0, kEps);
  EXPECT_NEAR(route.closest_arc_length({5.0, 1.0}), 5.0, kEps);
  EXPECT_NEAR(route.closest_arc_length({4.5, -0.5}), 4.0, kEps);  // beyond the corner
  EXPECT_NEAR(route.closest_arc_length({-1.0, -1.0}), 0.0, kEps);
  EXPECT_NEAR(route.closest_arc_length({4.0, 10.0}), 7.0, kEps);
  // Equally close to both legs (1 m): the smaller arc length.
  EXPECT_NEAR(route.closest_arc_length({3.0, 1.0}), 3.0, kEps);
  for (double s = 0.0; s <= 7.0; s += 0.25) {
    EXPECT_NEAR(route.closest_arc_length(route.point_at(s)), s, 1e-9) << "s = " << s;
  }
}

TEST(RouteReference, RefusesBadRoutes) {
  EXPECT_FALSE(RouteReference::create({{0.0, 0.0}}, 1.0, 0));
  EXPECT_FALSE(RouteReference::create({{0.0, 0.0}, {0.0, 0.0}}, 1.0, 0));
  EXPECT_FALSE(RouteReference::create({{0.0, 0.0}, {1.0, 0.0}}, 0.0, 0));
  EXPECT_FALSE(RouteReference::create({{0.0, 0.0}, {1.0, 0.0}}, -1.0, 0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto bad = RouteReference::create({{0.0, 0.0}, {nan, 0.0}}, 1.0, 0);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("not finite"), std::string::npos) << bad.error().message;
}

TEST(RouteReference, FromFormationReproducesTheManagersReference) {
  const RouteReference route = l_route();
  Formation f;
  f.id = 4;
  f.reference_path = route.points();
  f.reference_speed = route.speed();
  f.reference_time = from_seconds(15.0);
  f.reference_arc_length = route.arc_length_at(f.reference_time);
  const Result<RouteReference> copy = RouteReference::from_formation(f);
  ASSERT_TRUE(copy.ok()) << copy.error().message;
  EXPECT_EQ(copy->start_time(), route.start_time());
  for (double t : {0.0, 10.0, 12.5, 21.0, 30.0}) {
    const TimeNs tn = from_seconds(t);
    EXPECT_NEAR((copy->pose_at(tn).position - route.pose_at(tn).position).norm(), 0.0, kEps);
  }
}

TEST(RouteReference, FromFormationRefusesAStandingOrInconsistentReference) {
  Formation f;
  f.id = 2;
  f.reference_path = {{0.0, 0.0}, {1.0, 0.0}};
  f.reference_speed = 0.0;
  const Result<RouteReference> standing = RouteReference::from_formation(f);
  ASSERT_FALSE(standing.ok());
  EXPECT_NE(standing.error().message.find("formation 2"), std::string::npos);
  f.reference_speed = 0.5;
  f.reference_arc_length = 1.5;  // beyond the 1 m path
  EXPECT_FALSE(RouteReference::from_formation(f).ok());
  f.reference_arc_length = 0.5;
  EXPECT_TRUE(RouteReference::from_formation(f).ok());
}

}  // namespace
}  // namespace react::formation
