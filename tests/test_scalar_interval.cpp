// ScalarInterval: an asymmetric [lower, upper] around the reference of a 1-D command (eq. 10).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>

#include "support/command_tasks.hpp"
#include "support/per_step_units.hpp"
#include "wbik/intervals/scalar_interval.hpp"

using wbik_test::AxisCommandTask;
using wbik_test::VectorCommandTask;

using wbik_test::kPerStep;
using wbik_test::kUncapped;

namespace {

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Eigen::VectorXd scalar(double value) {
  return Eigen::VectorXd::Constant(1, value);
}

/// The solver's order of calls: command := reference, then the interval with dH/dx.
void step(VectorCommandTask& task, wbik::Interval& interval, double gradient) {
  task.resetCommand();
  interval.apply(scalar(gradient));
}

TEST(ScalarInterval, BindsOnlyToOneDimensionalCommands) {
  VectorCommandTask one(1), three(3);
  AxisCommandTask axis;
  wbik::ScalarInterval interval(-0.1, 0.2, 1.0, kPerStep);
  interval.setMaxSpeed(kUncapped);
  EXPECT_THROW(interval.bind(three), std::invalid_argument);
  EXPECT_THROW(interval.bind(axis), std::invalid_argument);
  EXPECT_NO_THROW(interval.bind(one));
  EXPECT_EQ(interval.offset(), 0.0);
}

TEST(ScalarInterval, StopsAtEitherAsymmetricLimit) {
  VectorCommandTask task(1);
  task.setReference(scalar(1.0));
  wbik::ScalarInterval interval(-0.25, 0.5, 0.1, kPerStep);
  interval.setMaxSpeed(kUncapped);
  interval.bind(task);
  for (int k = 0; k < 4; ++k)
    step(task, interval, -1.0);  // eq. 10: +0.1 per step
  EXPECT_NEAR(interval.offset(), 0.4, 1e-15);
  EXPECT_NEAR(task.command()[0], 1.4, 1e-15);
  step(task, interval, -1.0);
  step(task, interval, -1.0);
  EXPECT_EQ(interval.offset(), 0.5);
  EXPECT_EQ(task.command()[0], 1.5);
  for (int k = 0; k < 20; ++k)
    step(task, interval, 1.0);
  EXPECT_EQ(interval.offset(), -0.25);
  EXPECT_EQ(task.command()[0], 0.75);
}

TEST(ScalarInterval, RandomStepsStayInsideAndFollowTheGradientSign) {
  std::mt19937 rng(23);
  for (int trial = 0; trial < 500; ++trial) {
    const double lower = trial % 7 == 0 ? 0.0 : -uniform(rng, 0.0, 1.0);
    const double upper = trial % 5 == 0 ? 0.0 : uniform(rng, 0.0, 1.0);
    const double alpha = uniform(rng, 0.01, 3.0);
    VectorCommandTask task(1);
    task.setReference(scalar(uniform(rng, -3.0, 3.0)));
    wbik::ScalarInterval interval(lower, upper, alpha, kPerStep);
    interval.setMaxSpeed(kUncapped);
    interval.bind(task);
    for (int k = 0; k < 20; ++k) {
      const double gradient = uniform(rng, -1.0, 1.0);
      const double before = interval.offset();
      step(task, interval, gradient);
      const double taken = interval.offset() - before;
      ASSERT_GE(interval.offset(), lower);
      ASSERT_LE(interval.offset(), upper);
      ASSERT_GE(taken * (-alpha * gradient), 0.0);
      ASSERT_LE(std::abs(taken), alpha * std::abs(gradient) + 1e-15);
      ASSERT_EQ(task.command()[0], task.reference()[0] + interval.offset());
    }
  }
}

TEST(ScalarInterval, ZeroWidthGivesTheReferenceBitForBit) {
  std::mt19937 rng(29);
  VectorCommandTask task(1);
  wbik::ScalarInterval interval(0.0, 0.0, 2.0, kPerStep);
  interval.setMaxSpeed(kUncapped);
  interval.bind(task);
  for (int k = 0; k < 200; ++k) {
    const double reference = k % 10 == 0 ? -0.0 : uniform(rng, -4.0, 4.0);
    task.setReference(scalar(reference));
    step(task, interval, uniform(rng, -100.0, 100.0));
    ASSERT_EQ(std::memcmp(task.command().data(), &reference, sizeof(double)), 0);
  }
}

TEST(ScalarInterval, NarrowingPullsTheCommandInsideAtOnce) {
  VectorCommandTask task(1);
  wbik::ScalarInterval interval(-1.0, 1.0, 0.5, kPerStep);
  interval.setMaxSpeed(kUncapped);
  interval.bind(task);
  for (int k = 0; k < 5; ++k)
    step(task, interval, -1.0);
  ASSERT_EQ(interval.offset(), 1.0);
  interval.setLimits(-0.5, 0.3);
  EXPECT_EQ(interval.offset(), 0.3);
  step(task, interval, -1.0);
  EXPECT_EQ(interval.offset(), 0.3);
  EXPECT_EQ(task.command()[0], 0.3);
  interval.setLimits(-0.5, 0.0);
  step(task, interval, 0.0);
  EXPECT_EQ(task.command()[0], task.reference()[0]);
  interval.setLimits(-2.0, 2.0);  // growing keeps the offset, the next steps use the room
  step(task, interval, -1.0);
  EXPECT_EQ(interval.offset(), 0.5);
}

TEST(ScalarInterval, InvalidLimitsThrowAndKeepThePreviousOnes) {
  VectorCommandTask task(1);
  wbik::ScalarInterval interval(-0.2, 0.4, 0.5, kPerStep);
  interval.setMaxSpeed(kUncapped);
  interval.bind(task);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(interval.setLimits(0.1, 0.4), std::invalid_argument);    // lower > 0
  EXPECT_THROW(interval.setLimits(-0.2, -0.1), std::invalid_argument);  // upper < 0
  EXPECT_THROW(interval.setLimits(nan, 0.4), std::invalid_argument);
  EXPECT_THROW(interval.setLimits(-0.2, nan), std::invalid_argument);
  EXPECT_EQ(interval.lower(), -0.2);
  EXPECT_EQ(interval.upper(), 0.4);
  EXPECT_THROW(wbik::ScalarInterval(0.1, 0.2, 1.0, kPerStep), std::invalid_argument);
  EXPECT_THROW(wbik::ScalarInterval(-0.1, 0.2, nan, kPerStep), std::invalid_argument);
}

TEST(ScalarInterval, AMovingReferenceDragsTheInterval) {
  VectorCommandTask task(1);
  wbik::ScalarInterval interval(-0.1, 0.3, 0.05, kPerStep);
  interval.setMaxSpeed(kUncapped);
  interval.bind(task);
  for (int k = 0; k < 100; ++k) {
    task.setReference(scalar(std::sin(0.1 * k)));
    step(task, interval, -1.0);
    const double relative = task.command()[0] - task.reference()[0];
    ASSERT_GE(relative, -0.1 - 1e-15);
    ASSERT_LE(relative, 0.3 + 1e-15);
  }
  EXPECT_NEAR(task.command()[0], std::sin(9.9) + 0.3, 1e-15);
}

TEST(ScalarInterval, QuadraticCostDecreasesAndReachesTheConstrainedMinimum) {
  // H(x) = q/2 (x - c)^2: with alpha * q < 2 every step lowers H; the end point is c when the
  // interval contains it, the nearest limit otherwise.
  std::mt19937 rng(31);
  for (int trial = 0; trial < 500; ++trial) {
    const double q = uniform(rng, 0.1, 10.0), c = uniform(rng, -2.0, 2.0);
    const double lower = -uniform(rng, 0.0, 1.0), upper = uniform(rng, 0.0, 1.0);
    VectorCommandTask task(1);
    task.setReference(scalar(uniform(rng, -1.0, 1.0)));
    task.resetCommand();
    wbik::ScalarInterval interval(lower, upper, uniform(rng, 0.05, 1.9) / q, kPerStep);
    interval.setMaxSpeed(kUncapped);
    interval.bind(task);
    double h = 0.5 * q * std::pow(task.command()[0] - c, 2);
    for (int k = 0; k < 2000; ++k) {
      step(task, interval, q * (task.command()[0] - c));
      const double h_next = 0.5 * q * std::pow(task.command()[0] - c, 2);
      ASSERT_LE(h_next, h + 1e-15);
      h = h_next;
    }
    const double reference = task.reference()[0];
    EXPECT_NEAR(task.command()[0], std::min(std::max(c, reference + lower), reference + upper),
                1e-9);
  }
}

}  // namespace
