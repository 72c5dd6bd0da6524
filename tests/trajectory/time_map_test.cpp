#include "react/trajectory/time_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace react::trajectory {
namespace {

TEST(TimeMap, PositiveMonotoneAndItsDerivativeMatchesFiniteDifferences) {
  double previous = 0.0;
  for (double tau = -50.0; tau <= 50.0; tau += 0.01) {
    const double t = duration_from_tau(tau);
    EXPECT_GT(t, 0.0) << tau;
    EXPECT_GT(t, previous) << tau;
    previous = t;
    const double h = 1e-6;
    const double fd = (duration_from_tau(tau + h) - duration_from_tau(tau - h)) / (2.0 * h);
    const double d = duration_derivative(tau);
    EXPECT_GT(d, 0.0) << tau;
    EXPECT_NEAR(fd, d, 1e-6 * std::max(1.0, std::abs(d))) << tau;
  }
  EXPECT_DOUBLE_EQ(duration_from_tau(0.0), 1.0);
  EXPECT_DOUBLE_EQ(duration_derivative(0.0), 1.0);
  EXPECT_GT(duration_from_tau(-1e6), 0.0);
  EXPECT_TRUE(std::isfinite(duration_from_tau(1e6)));
}

TEST(TimeMap, C2AtZero) {
  const double h = 1e-4;
  const double right = (duration_derivative(h) - duration_derivative(0.0)) / h;
  const double left = (duration_derivative(0.0) - duration_derivative(-h)) / h;
  EXPECT_NEAR(right, 1.0, 1e-3);
  EXPECT_NEAR(left, 1.0, 1e-3);
}

TEST(TimeMap, InverseRoundTrips) {
  for (double tau = -30.0; tau <= 30.0; tau += 0.137) {
    const Result<double> back = tau_from_duration(duration_from_tau(tau));
    ASSERT_TRUE(back.ok());
    EXPECT_NEAR(*back, tau, 1e-9 * std::max(1.0, std::abs(tau))) << tau;
  }
  for (const double t : {1e-6, 0.01, 0.5, 0.999, 1.0, 1.5, 10.0, 1e4}) {
    const Result<double> tau = tau_from_duration(t);
    ASSERT_TRUE(tau.ok());
    EXPECT_NEAR(duration_from_tau(*tau), t, 1e-12 * std::max(1.0, t)) << t;
  }
}

TEST(TimeMap, RejectsNonPositiveOrNonFiniteDurations) {
  for (const double t : {0.0, -1.0, std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::quiet_NaN()}) {
    const Result<double> tau = tau_from_duration(t);
    ASSERT_FALSE(tau.ok()) << t;
    EXPECT_NE(tau.error().message.find("positive"), std::string::npos);
  }
}

TEST(TimeMap, VectorHelpers) {
  Eigen::VectorXd tau(3);
  tau << -1.0, 0.0, 2.0;
  Eigen::VectorXd t;
  durations_from_tau(tau, t);
  ASSERT_EQ(t.size(), 3);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(t(i), duration_from_tau(tau(i)));
  Eigen::VectorXd g = Eigen::VectorXd::Ones(3);
  ASSERT_TRUE(tau_gradient(tau, g, g).ok());  // in place
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(g(i), duration_derivative(tau(i)));
  Eigen::VectorXd wrong = Eigen::VectorXd::Ones(2);
  EXPECT_FALSE(tau_gradient(tau, wrong, g).ok());
}

}  // namespace
}  // namespace react::trajectory
