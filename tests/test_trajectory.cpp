#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "support/allocation_counter.hpp"
#include "wbik/trajectory.hpp"

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

double factorial(int n) {
  double f = 1.0;
  for (int i = 2; i <= n; ++i)
    f *= i;
  return f;
}

// Step response of 1 / (1 + T s)^n (an Erlang distribution function) and its derivative.
double chainStepResponse(int n, double t, double T) {
  double sum = 0.0;
  for (int j = 0; j < n; ++j)
    sum += std::pow(t / T, j) / factorial(j);
  return 1.0 - std::exp(-t / T) * sum;
}
double chainStepResponseRate(int n, double t, double T) {
  return std::exp(-t / T) * std::pow(t / T, n - 1) / factorial(n - 1) / T;
}

// Steps of random length in [dt_min, dt_max] that end exactly on `t_end`.
std::vector<double> randomPartition(double t_end, double dt_min, double dt_max, std::mt19937& rng) {
  std::uniform_real_distribution<double> length(dt_min, dt_max);
  std::vector<double> steps;
  double t = 0.0;
  while (t < t_end) {
    const double dt = std::min(length(rng), t_end - t);
    steps.push_back(dt);
    t += dt;
  }
  return steps;
}

template <int N>
void expectUnlimitedStepResponseIsExact(double speed_limit) {
  SCOPED_TRACE("order " + std::to_string(N));
  const double T = 0.2, height = 1.7;
  wbik::LowPassTrajectory<N> trajectory(T, speed_limit);
  std::mt19937 rng(11 + N);
  double t = 0.0;
  for (double dt : randomPartition(3.0, 1e-4, 0.08, rng)) {
    trajectory.step(height, dt);
    t += dt;
    ASSERT_NEAR(trajectory.value(), height * chainStepResponse(N, t, T), 1e-12) << "t = " << t;
    ASSERT_NEAR(trajectory.velocity(), height * chainStepResponseRate(N, t, T), 1e-11);
  }
}

TEST(LowPassTrajectory, UnlimitedStepResponseIsTheCriticallyDampedChainForAnyStepSizes) {
  expectUnlimitedStepResponseIsExact<1>(kInf);
  expectUnlimitedStepResponseIsExact<2>(kInf);
  expectUnlimitedStepResponseIsExact<3>(kInf);
  expectUnlimitedStepResponseIsExact<4>(kInf);
  // A limit above the largest speed the step needs (height / T) never acts.
  expectUnlimitedStepResponseIsExact<3>(1.7 / 0.2 + 1e-9);
}

TEST(LowPassTrajectory, SaturatedRampMatchesHandComputation) {
  const double T = 0.5, V = 1.0, target = 10.0;
  // Order 1: constant speed V until the error is V T, then exponential.
  wbik::LowPassTrajectory<1> first(T, V);
  // Order 2 during the ramp: the lag behind a ramp from rest, V (t - T + T exp(-t/T)).
  wbik::LowPassTrajectory<2> second(T, V);
  const double ramp_end = (target - V * T) / V;
  const double dt = 0.01;
  for (int i = 1; i <= 1500; ++i) {
    const double t = i * dt;
    first.step(target, dt);
    second.step(target, dt);
    const double expected_first =
        t <= ramp_end ? V * t : target - V * T * std::exp(-(t - ramp_end) / T);
    ASSERT_NEAR(first.value(), expected_first, 1e-10) << "t = " << t;
    if (t <= ramp_end) {
      ASSERT_NEAR(second.value(), V * (t - T + T * std::exp(-t / T)), 1e-10) << "t = " << t;
      ASSERT_NEAR(second.velocity(), V * (1.0 - std::exp(-t / T)), 1e-10);
    }
  }
}

TEST(LowPassTrajectory, SpeedLimitHoldsForRandomTargetsAndStepSizesAndIsReached) {
  const double T = 0.15, V = 0.8;
  wbik::LowPassTrajectory<3> trajectory(T, V, 0.3);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> target_draw(-3.0, 3.0), hold(0.05, 4.0),
      dt_draw(1e-4, 0.03);
  double fastest = 0.0;
  for (int segment = 0; segment < 60; ++segment) {
    const double target = target_draw(rng);
    const double duration = hold(rng);
    for (double t = 0.0; t < duration;) {
      const double dt = dt_draw(rng);
      const double before = trajectory.value();
      trajectory.step(target, dt);
      t += dt;
      const double mean_speed = std::abs(trajectory.value() - before) / dt;
      ASSERT_LE(mean_speed, V * (1.0 + 1e-9));
      ASSERT_LE(std::abs(trajectory.velocity()), V * (1.0 + 1e-12));
      fastest = std::max(fastest, mean_speed);
    }
  }
  // Long moves are mostly at the limit: the filter is speed limited, not merely slow.
  EXPECT_GT(fastest, 0.99 * V);
}

template <int N>
void expectConvergenceWithoutOvershoot(double start, double goal) {
  SCOPED_TRACE("order " + std::to_string(N) + ", " + std::to_string(start) + " -> " +
               std::to_string(goal));
  const double T = 0.1, V = 2.0, dt = 1e-3;
  wbik::LowPassTrajectory<N> trajectory(T, V, start);
  const double direction = goal > start ? 1.0 : -1.0;
  // The ramp at full speed plus a generous tail for the chain of lags.
  const double duration = std::abs(goal - start) / V + 30.0 * N * T;
  double previous = start;
  for (double t = 0.0; t < duration; t += dt) {
    const double y = trajectory.step(goal, dt);
    ASSERT_GE(direction * (y - previous), -1e-14) << "not monotone at t = " << t;
    ASSERT_LE(direction * (y - goal), 1e-14) << "overshoot at t = " << t;
    previous = y;
  }
  EXPECT_NEAR(trajectory.value(), goal, 1e-9);
  EXPECT_NEAR(trajectory.velocity(), 0.0, 1e-9);
  EXPECT_TRUE(trajectory.settled(1e-9));
  EXPECT_EQ(trajectory.target(), goal);
}

TEST(LowPassTrajectory, ConvergesToTheTargetWithoutOvershoot) {
  expectConvergenceWithoutOvershoot<1>(0.0, kPi);
  expectConvergenceWithoutOvershoot<2>(0.0, kPi);
  expectConvergenceWithoutOvershoot<3>(0.0, kPi);
  expectConvergenceWithoutOvershoot<3>(kPi, 0.0);
  expectConvergenceWithoutOvershoot<3>(0.0, 0.05);  // short: never reaches the limit
  expectConvergenceWithoutOvershoot<5>(-2.0, 7.0);
}

struct Sampled {
  std::vector<double> value, velocity, acceleration;
};

// The pouring schedule: 0 -> pi at 0.5 s, back to 0 at 4 s, sampled every dt.
template <int N>
Sampled pouringProfile(double T, double V, double dt) {
  wbik::LowPassTrajectory<N> trajectory(T, V);
  Sampled s;
  for (int i = 0; i * dt < 8.0; ++i) {
    const double t = i * dt;
    const double target = t < 0.5 ? 0.0 : t < 4.0 ? kPi : 0.0;
    trajectory.step(target, dt);
    s.value.push_back(trajectory.value());
    s.velocity.push_back(trajectory.velocity());
    s.acceleration.push_back(trajectory.acceleration());
  }
  return s;
}

// Largest |k-th finite difference| / dt^k.
double largestDifference(const std::vector<double>& x, int k, double dt) {
  std::vector<double> d = x;
  for (int pass = 0; pass < k; ++pass) {
    for (std::size_t i = 0; i + 1 < d.size(); ++i)
      d[i] = (d[i + 1] - d[i]) / dt;
    d.pop_back();
  }
  double largest = 0.0;
  for (double v : d)
    largest = std::max(largest, std::abs(v));
  return largest;
}

TEST(LowPassTrajectory, ThirdOrderHasBoundedContinuousAcceleration) {
  const double T = 0.12, V = 1.5, dt = 1e-3;
  const Sampled s = pouringProfile<3>(T, V, dt);
  // Successive differences of the samples: velocity, acceleration and jerk stay within the
  // bounds of the continuous filter, so nothing jumps from one step to the next.
  EXPECT_LE(largestDifference(s.value, 1, dt), V * (1.0 + 1e-9));
  EXPECT_LE(largestDifference(s.value, 2, dt), 2.0 * V / T * (1.0 + 1e-6));
  EXPECT_LE(largestDifference(s.value, 3, dt), 4.0 * V / (T * T) * (1.0 + 1e-6));
  // The exact velocity and acceleration agree with central differences of the samples (to the
  // differences' own error, set by the jerk bound).
  const double jerk_bound = 4.0 * V / (T * T);
  for (std::size_t i = 1; i + 1 < s.value.size(); ++i) {
    ASSERT_NEAR(s.velocity[i], (s.value[i + 1] - s.value[i - 1]) / (2 * dt), 1e-3) << i;
    ASSERT_NEAR(s.acceleration[i], (s.value[i + 1] - 2 * s.value[i] + s.value[i - 1]) / (dt * dt),
                jerk_bound * dt)
        << i;
  }
  // The acceleration is actually used, not vanishingly small.
  EXPECT_GT(largestDifference(s.value, 2, dt), 0.3 * V / T);
}

TEST(LowPassTrajectory, LowerOrdersJumpWhereTheThirdOrderDoesNot) {
  // The same measure detects the kinks of the simpler filters, so the test above can fail.
  const double T = 0.12, V = 1.5, dt = 1e-3;
  // Order 1: the velocity jumps to the limit when the target changes.
  EXPECT_GT(largestDifference(pouringProfile<1>(T, V, dt).value, 2, dt) * dt, 0.9 * V);
  // Order 2: the velocity is continuous but the acceleration jumps by V / T (seen as V / 2T by
  // the central second difference, which averages over two steps).
  const Sampled second = pouringProfile<2>(T, V, dt);
  EXPECT_LE(largestDifference(second.value, 2, dt), 2.0 * V / T * (1.0 + 1e-6));
  EXPECT_GT(largestDifference(second.value, 3, dt) * dt, 0.4 * V / T);
  // Order 3: the acceleration changes by at most 4 V / T^2 per unit time.
  EXPECT_LT(largestDifference(pouringProfile<3>(T, V, dt).value, 3, dt) * dt, 0.05 * V / T);
}

TEST(LowPassTrajectory, OneStepEqualsManySmallerStepsAcrossTheSaturationSwitch) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> target_draw(-5.0, 5.0), dt_draw(0.01, 1.0);
  std::uniform_int_distribution<int> split_draw(2, 9);
  wbik::LowPassTrajectory<4> trajectory(0.3, 1.2, 0.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double target = target_draw(rng), dt = dt_draw(rng);
    const int split = split_draw(rng);
    wbik::LowPassTrajectory<4> fine = trajectory;
    for (int i = 0; i < split; ++i)
      fine.step(target, dt / split);
    trajectory.step(target, dt);
    for (int k = 0; k < 4; ++k)
      ASSERT_NEAR(fine.stages()[static_cast<std::size_t>(k)],
                  trajectory.stages()[static_cast<std::size_t>(k)], 1e-12)
          << "trial " << trial << ", stage " << k;
  }
}

TEST(LowPassTrajectory, ResetPutsTheTrajectoryAtRest) {
  wbik::LowPassTrajectory<3> trajectory(0.1, 1.0);
  for (int i = 0; i < 100; ++i)
    trajectory.step(2.0, 0.01);
  ASSERT_GT(std::abs(trajectory.velocity()), 0.1);
  trajectory.reset(-0.4);
  EXPECT_EQ(trajectory.value(), -0.4);
  EXPECT_EQ(trajectory.target(), -0.4);
  EXPECT_EQ(trajectory.velocity(), 0.0);
  EXPECT_EQ(trajectory.acceleration(), 0.0);
  EXPECT_TRUE(trajectory.settled(0.0));
  // At rest on its target, it stays there.
  EXPECT_EQ(trajectory.step(-0.4, 0.5), -0.4);
}

TEST(LowPassTrajectory, InvalidArgumentsThrow) {
  using Trajectory = wbik::LowPassTrajectory<3>;
  for (double T : {0.0, -0.1, kInf, kNaN})
    EXPECT_THROW(Trajectory(T, 1.0), std::invalid_argument) << "time constant " << T;
  for (double V : {0.0, -1.0, kNaN})
    EXPECT_THROW(Trajectory(0.1, V), std::invalid_argument) << "speed limit " << V;
  EXPECT_THROW(Trajectory(0.1, 1.0, kNaN), std::invalid_argument);
  EXPECT_THROW(Trajectory(0.1, 1.0, kInf), std::invalid_argument);
  Trajectory trajectory(0.1, 1.0);
  EXPECT_THROW(trajectory.reset(kNaN), std::invalid_argument);
  try {
    Trajectory(-2.0, 1.0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("time constant"), std::string::npos) << e.what();
  }
}

TEST(LowPassTrajectory, InvalidStepsLeaveTheStateUnchanged) {
  wbik::LowPassTrajectory<3> trajectory(0.1, 1.0);
  for (int i = 0; i < 30; ++i)
    trajectory.step(1.0, 0.01);
  const auto stages = trajectory.stages();
  trajectory.step(1.0, 0.0);
  trajectory.step(1.0, -0.01);
  trajectory.step(1.0, kNaN);
  trajectory.step(1.0, kInf);
  trajectory.step(kNaN, 0.01);
  trajectory.step(kInf, 0.01);
  EXPECT_EQ(trajectory.stages(), stages);
  EXPECT_EQ(trajectory.target(), 1.0);
}

TEST(LowPassTrajectory, StepDoesNotAllocate) {
  wbik::LowPassTrajectory<3> trajectory(0.2, 1.0);
  double sum = 0.0;
  ASSERT_EQ(wbik_test::missedControlAllocations(), 0)
      << "the counter must count, or a zero proves nothing";
  wbik_test::AllocationScope scope;
  for (int i = 0; i < 5000; ++i) {
    sum += trajectory.step(i < 2500 ? kPi : 0.0, 1e-3);
    sum += trajectory.velocity() + trajectory.acceleration();
  }
  EXPECT_EQ(scope.count(), 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
