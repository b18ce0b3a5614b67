// EllipsoidInterval: the displacement is projected exactly onto an axis-aligned ellipsoid.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>

#include "support/command_tasks.hpp"
#include "support/per_step_units.hpp"
#include "wbik/intervals/ellipsoid_interval.hpp"

using wbik_test::AxisCommandTask;
using wbik_test::VectorCommandTask;

using wbik_test::kPerStep;
using wbik_test::kUncapped;

namespace {

using Eigen::VectorXd;

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
VectorXd uniformVector(std::mt19937& rng, int n, double lo, double hi) {
  VectorXd v(n);
  for (int i = 0; i < n; ++i)
    v[i] = uniform(rng, lo, hi);
  return v;
}

/// |diag(r)^-1 x|, 1 on the surface; axes of zero radius must hold x = 0 (else infinity).
double normalisedRadius(const VectorXd& x, const VectorXd& radii) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (radii[i] == 0.0) {
      if (x[i] != 0.0) return std::numeric_limits<double>::infinity();
      continue;
    }
    sum += (x[i] / radii[i]) * (x[i] / radii[i]);
  }
  return std::sqrt(sum);
}

void step(VectorCommandTask& task, wbik::Interval& interval, const VectorXd& gradient) {
  task.resetCommand();
  interval.apply(gradient);
}

/// Sets the interval's displacement to exactly `target` (from zero, with alpha = 1).
void moveTo(VectorCommandTask& task, wbik::EllipsoidInterval& interval, const VectorXd& target) {
  const double alpha = interval.stepWidth();
  interval.reset();
  interval.setRate(1.0);
  step(task, interval, -target);
  interval.setRate(alpha);
}

TEST(EllipsoidInterval, ProjectionIsTheNearestPointOfTheEllipsoid) {
  std::mt19937 rng(37);
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 1 + trial % 4;
    VectorXd radii = uniformVector(rng, n, 0.05, 2.0);
    if (trial % 9 == 0) radii[trial % n] = 0.0;
    VectorCommandTask task(n);
    wbik::EllipsoidInterval interval(radii, 1.0, kPerStep);
    interval.setMaxSpeed(kUncapped);
    interval.bind(task);
    const VectorXd y = uniformVector(rng, n, -3.0, 3.0) * std::pow(10.0, uniform(rng, -1, 2));
    moveTo(task, interval, y);
    const VectorXd p = interval.displacement();
    ASSERT_LE(normalisedRadius(p, radii), 1.0 + 1e-12);
    // A zero radius pins its axis; the free axes form a smaller ellipsoid.
    const VectorXd y_free = (radii.array() > 0.0).select(y.array(), 0.0).matrix();
    if (normalisedRadius(y_free, radii) <= 1.0) {
      ASSERT_EQ(p, y_free);
      continue;
    }
    ASSERT_NEAR(normalisedRadius(p, radii), 1.0, 1e-12);
    // No other point of the ellipsoid (surface samples, scaled inward too) is closer to y.
    for (int probe = 0; probe < 20; ++probe) {
      VectorXd q = uniformVector(rng, n, -1.0, 1.0);
      q = radii.cwiseProduct(q / std::max(1e-300, q.norm())) * uniform(rng, 0.9, 1.0);
      ASSERT_LE((y - p).norm(), (y - q).norm() + 1e-10 * (1 + y.norm()));
    }
    // First-order optimality: y - p is along the outward normal diag(r^-2) p of the free axes.
    VectorXd normal = VectorXd::Zero(n), residual = y - p;
    for (int i = 0; i < n; ++i) {
      if (radii[i] > 0.0) {
        normal[i] = p[i] / (radii[i] * radii[i]);
      } else {
        residual[i] = 0.0;  // a pinned axis takes any residual
      }
    }
    ASSERT_GE(residual.dot(normal), 0.0);
    ASSERT_NEAR(residual.normalized().dot(normal.normalized()), 1.0, 1e-9);
  }
}

TEST(EllipsoidInterval, ASphereProjectsRadially) {
  VectorCommandTask task(3);
  wbik::EllipsoidInterval sphere(VectorXd::Constant(3, 0.5), 1.0, kPerStep);
  sphere.setMaxSpeed(kUncapped);
  sphere.bind(task);
  const Eigen::Vector3d y(3.0, -4.0, 12.0);  // |y| = 13
  moveTo(task, sphere, y);
  EXPECT_TRUE(sphere.displacement().isApprox(y * (0.5 / 13.0), 1e-15));
}

TEST(EllipsoidInterval, RandomStepsStayInsideAndNeverTurnMoreThan90Degrees) {
  std::mt19937 rng(41);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 5;
    VectorXd radii = uniformVector(rng, n, 0.01, 1.0);
    if (trial % 4 == 0) radii[trial % n] = 0.0;
    const double alpha = uniform(rng, 0.05, 2.0);
    VectorCommandTask task(n);
    task.setReference(uniformVector(rng, n, -1.0, 1.0));
    wbik::EllipsoidInterval interval(radii, alpha, kPerStep);
    interval.setMaxSpeed(kUncapped);
    interval.bind(task);
    for (int k = 0; k < 40; ++k) {
      const VectorXd gradient = uniformVector(rng, n, -1.0, 1.0);
      const VectorXd before = interval.displacement();
      step(task, interval, gradient);
      const VectorXd unclipped = -alpha * gradient;
      const VectorXd taken = interval.displacement() - before;
      ASSERT_LE(normalisedRadius(interval.displacement(), radii), 1.0 + 1e-12);
      ASSERT_GE(taken.dot(unclipped), -1e-15);
      ASSERT_LE(taken.norm(), unclipped.norm() * (1 + 1e-9) + 1e-15);
      ASSERT_EQ(task.command(), task.reference() + interval.displacement());
    }
  }
}

TEST(EllipsoidInterval, ZeroRadiiGiveTheReferenceBitForBit) {
  std::mt19937 rng(43);
  VectorCommandTask with(3), without(3);
  wbik::EllipsoidInterval interval(VectorXd::Zero(3), 0.7, kPerStep);
  interval.setMaxSpeed(kUncapped);
  interval.bind(with);
  for (int k = 0; k < 300; ++k) {
    VectorXd reference = uniformVector(rng, 3, -2.0, 2.0);
    reference[k % 3] = -0.0;
    with.setReference(reference);
    without.setReference(reference);
    without.resetCommand();
    step(with, interval, uniformVector(rng, 3, -10.0, 10.0));
    ASSERT_EQ(std::memcmp(with.command().data(), without.command().data(), 3 * sizeof(double)), 0);
  }
}

TEST(EllipsoidInterval, ResizingMidMotionIsInsideAfterOneApply) {
  std::mt19937 rng(47);
  for (int trial = 0; trial < 200; ++trial) {
    VectorCommandTask task(3);
    wbik::EllipsoidInterval interval(Eigen::Vector3d(1.0, 2.0, 0.5), 0.3, kPerStep);
    interval.setMaxSpeed(kUncapped);
    interval.bind(task);
    const VectorXd push = uniformVector(rng, 3, -1.0, 1.0);
    for (int k = 0; k < 30; ++k)
      step(task, interval, push);
    const VectorXd smaller = uniformVector(rng, 3, 0.0, 0.4);
    interval.setRadii(smaller);
    EXPECT_LE(normalisedRadius(interval.displacement(), smaller), 1.0 + 1e-12);
    step(task, interval, push);
    EXPECT_LE(normalisedRadius(interval.displacement(), smaller), 1.0 + 1e-12);
    const VectorXd before = interval.displacement();
    interval.setRadii(Eigen::Vector3d(3.0, 3.0, 3.0));
    EXPECT_EQ(interval.displacement(), before);
    interval.setRadii(Eigen::Vector3d::Zero());
    step(task, interval, push);
    EXPECT_EQ(task.command(), task.reference());
  }
}

TEST(EllipsoidInterval, InvalidRadiiThrowAndKeepThePreviousEllipsoid) {
  VectorCommandTask task(2);
  wbik::EllipsoidInterval interval(Eigen::Vector2d(0.2, 0.3), 0.5, kPerStep);
  interval.setMaxSpeed(kUncapped);
  interval.bind(task);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(interval.setRadii(Eigen::Vector2d(-0.1, 0.3)), std::invalid_argument);
  EXPECT_THROW(interval.setRadii(Eigen::Vector2d(nan, 0.3)), std::invalid_argument);
  EXPECT_THROW(interval.setRadii(Eigen::Vector2d(inf, 0.3)), std::invalid_argument);
  EXPECT_THROW(interval.setRadii(Eigen::Vector3d(0.1, 0.1, 0.1)), std::invalid_argument);
  EXPECT_EQ(interval.radii(), Eigen::Vector2d(0.2, 0.3));
  VectorCommandTask three(3);
  wbik::EllipsoidInterval other(Eigen::Vector2d(0.2, 0.3), 0.5, kPerStep);
  other.setMaxSpeed(kUncapped);
  EXPECT_THROW(other.bind(three), std::invalid_argument);
}

TEST(EllipsoidInterval, QuadraticCostDecreasesAlongProjectedSteps) {
  std::mt19937 rng(53);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 3;
    const Eigen::MatrixXd A =
        Eigen::MatrixXd::NullaryExpr(n, n, [&] { return uniform(rng, -1, 1); });
    const Eigen::MatrixXd Q = A * A.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    const double lambda_max = Q.selfadjointView<Eigen::Lower>().eigenvalues().maxCoeff();
    const VectorXd center = uniformVector(rng, n, -2.0, 2.0);
    VectorCommandTask task(n);
    task.resetCommand();
    wbik::EllipsoidInterval interval(uniformVector(rng, n, 0.05, 1.0), 1.5 / lambda_max, kPerStep);
    interval.setMaxSpeed(kUncapped);
    interval.bind(task);
    auto cost = [&](const VectorXd& x) { return 0.5 * (x - center).dot(Q * (x - center)); };
    double h = cost(task.command());
    for (int k = 0; k < 500; ++k) {
      step(task, interval, Q * (task.command() - center));
      const double h_next = cost(task.command());
      ASSERT_LE(h_next, h + 1e-12 * (1 + h));
      h = h_next;
    }
  }
}

TEST(EllipsoidInterval, SlowDownBandAndMaxStep) {
  VectorCommandTask task(2);
  wbik::EllipsoidInterval interval(Eigen::Vector2d(1.0, 2.0), 0.1, kPerStep);
  interval.setMaxSpeed(kUncapped);
  interval.setSlowDownBand(0.25);
  interval.setMaxSpeed(0.04);
  interval.bind(task);
  double previous = 0.04;
  for (int k = 0; k < 300; ++k) {
    const VectorXd before = interval.displacement();
    step(task, interval, Eigen::Vector2d(-1.0, -1.0));
    const double rho = normalisedRadius(before, interval.radii());
    const double taken = (interval.displacement() - before).norm();
    const double expected =
        std::min(0.1 * std::sqrt(2.0) * std::min(1.0, (1.0 - rho) / 0.25), 0.04);
    ASSERT_NEAR(taken, expected, 1e-12);
    ASSERT_LE(taken, previous + 1e-15);
    ASSERT_LT(normalisedRadius(interval.displacement(), interval.radii()), 1.0);
    previous = taken;
  }
  EXPECT_LT(previous, 1e-6);
}

}  // namespace
