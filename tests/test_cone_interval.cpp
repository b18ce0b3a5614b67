// ConeInterval (Fig. 6, eq. 11-13): the command axis turns on the unit sphere inside a cone
// around the reference axis; exact rotations, exact clipping onto the rim, a moving reference.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>

#include "support/command_tasks.hpp"
#include "support/per_step_units.hpp"
#include "wbik/intervals/cone_interval.hpp"

using wbik_test::AxisCommandTask;
using wbik_test::VectorCommandTask;

using wbik_test::kPerStep;
using wbik_test::kUncapped;

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

const double kPi = std::acos(-1.0);

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
Vector3d randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  return Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
}
Vector2d randomVector2(std::mt19937& rng) {
  return Vector2d(uniform(rng, -1.0, 1.0), uniform(rng, -1.0, 1.0));
}
Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  return Eigen::AngleAxisd(uniform(rng, -kPi, kPi), randomUnit(rng)).toRotationMatrix();
}
/// A world -> auxiliary rotation whose z row is `z`, as the task builds it around its axis.
Eigen::Matrix3d auxiliaryAround(const Vector3d& z, std::mt19937& rng) {
  const Vector3d x = z.cross(randomUnit(rng)).normalized();
  Eigen::Matrix3d aux;
  aux.row(0) = x.transpose();
  aux.row(1) = z.cross(x).transpose();
  aux.row(2) = z.transpose();
  return aux;
}
double angle(const Vector3d& a, const Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

/// The tangential step of eq. 11 for task gradient g, computed independently of the interval.
Vector3d unclippedStep(const Eigen::Matrix3d& aux, const Vector2d& g, double alpha,
                       const Vector3d& command) {
  const Vector3d rotation = -alpha * (aux.transpose() * Vector3d(g.x(), g.y(), 0.0));
  return rotation.cross(command);
}
/// The command moved along its great circle by the tangent `step` (Eigen's angle-axis).
Vector3d propagated(const Vector3d& command, const Vector3d& step) {
  if (step.norm() == 0.0) return command;
  return Eigen::AngleAxisd(step.norm(), command.cross(step).normalized()) * command;
}

void step(AxisCommandTask& task, wbik::Interval& interval, const Vector2d& gradient) {
  task.resetCommand();
  interval.apply(gradient);
}

TEST(ConeInterval, BindsOnlyToAxisTasks) {
  VectorCommandTask vector(2);
  AxisCommandTask axis;
  axis.setReferenceAxis(Vector3d(1.0, 1.0, 0.0));
  wbik::ConeInterval cone(0.3, 1.0, kPerStep);
  cone.setMaxSpeed(kUncapped);
  EXPECT_THROW(cone.bind(vector), std::invalid_argument);
  EXPECT_NO_THROW(cone.bind(axis));
  EXPECT_EQ(cone.commandAxis(), axis.referenceAxis());
  EXPECT_EQ(cone.displacementAngle(), 0.0);
}

TEST(ConeInterval, RandomStepsStayInsideStayUnitAndNeverTurnMoreThan90Degrees) {
  std::mt19937 rng(59);
  int clipped = 0, free = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double max_angle =
        trial % 10 == 0 ? 0.0 : (trial % 10 == 1 ? kPi : uniform(rng, 0.0, kPi));
    const double alpha = uniform(rng, 0.05, 1.0);
    AxisCommandTask task;
    task.setReferenceAxis(randomUnit(rng));
    wbik::ConeInterval cone(max_angle, alpha, kPerStep);
    cone.setMaxSpeed(kUncapped);
    cone.bind(task);
    for (int k = 0; k < 40; ++k) {
      const Eigen::Matrix3d aux = randomRotation(rng);
      task.setAuxiliaryRotation(aux);
      const Vector2d gradient = randomVector2(rng) * std::pow(10.0, uniform(rng, -3.0, 0.6));
      const Vector3d before = cone.commandAxis();
      const Vector3d unclipped = unclippedStep(aux, gradient, alpha, before);
      const Vector3d target = propagated(before, unclipped);
      step(task, cone, gradient);
      const Vector3d after = cone.commandAxis();
      const Vector3d& reference = task.referenceAxis();
      ASSERT_EQ(task.commandAxis(), after);
      ASSERT_NEAR(after.norm(), 1.0, 1e-12);
      ASSERT_LE(angle(reference, after), max_angle + 1e-12);
      // The paper's argument: the clipped step is never more than 90 degrees off the unclipped
      // one. Taken as the exact chord this holds for any step, taken as the tangent of eq. 11
      // for steps up to 90 degrees (beyond, the great circle itself turns back).
      ASSERT_GE((after - before).dot(target - before), -1e-15);
      if (unclipped.norm() <= kPi / 2) {
        ASSERT_GE((after - before).dot(unclipped), -1e-15);
      }
      if (max_angle == 0.0) continue;
      if (angle(reference, target) <= max_angle) {
        // Inside: the exact rotation along the great circle of eq. 11's step.
        ASSERT_LE((after - target).norm(), 1e-12);
        ++free;
      } else {
        // Outside: on the rim, in the plane of a_ref and the propagated axis, on its side.
        ASSERT_NEAR(angle(reference, after), max_angle, 1e-12);
        ASSERT_NEAR(angle(reference, after) + angle(after, target), angle(reference, target), 1e-9);
        ++clipped;
      }
    }
  }
  EXPECT_GT(clipped, 1000);
  EXPECT_GT(free, 1000);
}

TEST(ConeInterval, SmallStepsFollowEquation11ToFirstOrder) {
  std::mt19937 rng(61);
  for (int trial = 0; trial < 200; ++trial) {
    AxisCommandTask task;
    task.setReferenceAxis(randomUnit(rng));
    const Eigen::Matrix3d aux = randomRotation(rng);
    task.setAuxiliaryRotation(aux);
    wbik::ConeInterval cone(kPi, 1e-4, kPerStep);
    cone.setMaxSpeed(kUncapped);
    cone.bind(task);
    const Vector2d gradient = randomVector2(rng);
    const Vector3d before = cone.commandAxis();
    step(task, cone, gradient);
    const Vector3d first_order = unclippedStep(aux, gradient, 1e-4, before);
    // The exact rotation differs from a + delta_a by a second-order term only.
    EXPECT_LE((cone.commandAxis() - before - first_order).norm(), first_order.squaredNorm());
    EXPECT_GT(first_order.norm(), 1e-6);
  }
}

TEST(ConeInterval, ZeroAngleGivesTheReferenceBitForBit) {
  std::mt19937 rng(67);
  AxisCommandTask task;
  wbik::ConeInterval cone(0.0, 2.0, kPerStep);
  cone.setMaxSpeed(kUncapped);
  cone.bind(task);
  for (int k = 0; k < 300; ++k) {
    Vector3d reference = randomUnit(rng);
    if (k % 7 == 0) reference = Vector3d(-0.0, 0.0, -1.0);
    task.setReferenceAxis(reference);
    task.setAuxiliaryRotation(randomRotation(rng));
    step(task, cone, randomVector2(rng) * 10.0);
    ASSERT_EQ(std::memcmp(task.commandAxis().data(), task.referenceAxis().data(), sizeof(Vector3d)),
              0);
  }
}

TEST(ConeInterval, AMovingReferenceDragsTheCommandByTheMinimalRotation) {
  std::mt19937 rng(71);
  AxisCommandTask task;
  task.setReferenceAxis(Vector3d::UnitZ());
  task.setAuxiliaryRotation(auxiliaryAround(Vector3d::UnitZ(), rng));
  wbik::ConeInterval cone(0.4, 0.1, kPerStep);
  cone.setMaxSpeed(kUncapped);
  cone.bind(task);
  for (int k = 0; k < 10; ++k)
    step(task, cone, Vector2d(1.0, 0.3));
  ASSERT_GT(cone.displacementAngle(), 0.1);
  for (int k = 1; k < 400; ++k) {
    const Vector3d old_reference = task.referenceAxis(), old_command = cone.commandAxis();
    const double t = 0.02 * k;
    task.setReferenceAxis(
        Vector3d(std::sin(t) * std::cos(3 * t), std::sin(t) * std::sin(3 * t), std::cos(t)));
    const bool push = k % 100 < 50;
    step(task, cone, push ? randomVector2(rng) : Vector2d::Zero());
    ASSERT_LE(angle(task.referenceAxis(), cone.commandAxis()), 0.4 + 1e-12);
    ASSERT_NEAR(cone.commandAxis().norm(), 1.0, 1e-12);
    if (!push) {
      const Vector3d expected =
          Eigen::Quaterniond::FromTwoVectors(old_reference, task.referenceAxis()) * old_command;
      ASSERT_LE((cone.commandAxis() - expected).norm(), 1e-12);
    }
  }
}

TEST(ConeInterval, AnUndisplacedCommandStaysExactlyOnAMovingReference) {
  std::mt19937 rng(73);
  AxisCommandTask task;
  wbik::ConeInterval cone(0.5, 1.0, kPerStep);
  cone.setMaxSpeed(kUncapped);
  cone.bind(task);
  for (int k = 0; k < 200; ++k) {
    task.setReferenceAxis(randomUnit(rng));
    step(task, cone, Vector2d::Zero());
    ASSERT_EQ(cone.commandAxis(), task.referenceAxis());
  }
}

TEST(ConeInterval, AntiparallelCommandStaysFiniteAndInside) {
  std::mt19937 rng(79);
  for (int trial = 0; trial < 200; ++trial) {
    AxisCommandTask task;
    const Vector3d reference = randomUnit(rng);
    task.setReferenceAxis(reference);
    const Eigen::Matrix3d aux = auxiliaryAround(reference, rng);
    task.setAuxiliaryRotation(aux);
    // A step of exactly pi turns the command onto -a_ref; with the whole sphere allowed it stays.
    wbik::ConeInterval cone(kPi, 1.0, kPerStep);
    cone.setMaxSpeed(kUncapped);
    cone.bind(task);
    step(task, cone, Vector2d(kPi, 0.0));
    ASSERT_NEAR(angle(reference, cone.commandAxis()), kPi, 1e-12);
    // The 2-D attitude task at its 180 degree singularity: aux z is the opposite axis.
    task.setAuxiliaryRotation(auxiliaryAround(-reference, rng));
    for (int k = 0; k < 5; ++k) {
      step(task, cone, randomVector2(rng) * 1e-8);
      ASSERT_TRUE(cone.commandAxis().allFinite());
      ASSERT_NEAR(cone.commandAxis().norm(), 1.0, 1e-12);
    }
    // Narrowing the cone at the antipode, where a_ref x a_cmd has no direction.
    const double narrow = uniform(rng, 0.0, 3.0);
    cone.setMaxAngle(narrow);
    ASSERT_TRUE(cone.commandAxis().allFinite());
    ASSERT_NEAR(cone.commandAxis().norm(), 1.0, 1e-12);
    ASSERT_LE(angle(reference, cone.commandAxis()), narrow + 1e-12);
    step(task, cone, randomVector2(rng));
    ASSERT_LE(angle(reference, cone.commandAxis()), narrow + 1e-12);
  }
}

TEST(ConeInterval, AStepOntoTheAntipodeIsClippedTowardTheMotion) {
  std::mt19937 rng(83);
  for (int trial = 0; trial < 100; ++trial) {
    AxisCommandTask task;
    const Vector3d reference = randomUnit(rng);
    task.setReferenceAxis(reference);
    const Eigen::Matrix3d aux = auxiliaryAround(reference, rng);
    task.setAuxiliaryRotation(aux);
    const double max_angle = uniform(rng, 0.01, 3.0);
    wbik::ConeInterval cone(max_angle, 1.0, kPerStep);
    cone.setMaxSpeed(kUncapped);
    cone.bind(task);
    const Vector2d gradient = Vector2d(std::cos(trial), std::sin(trial)) * kPi;
    const Vector3d motion = unclippedStep(aux, gradient, 1.0, reference);
    step(task, cone, gradient);
    const Vector3d expected =
        std::cos(max_angle) * reference + std::sin(max_angle) * motion.normalized();
    ASSERT_LE((cone.commandAxis() - expected).norm(), 1e-9);
  }
}

TEST(ConeInterval, ResizingMidMotionIsInsideAfterOneApply) {
  std::mt19937 rng(89);
  for (int trial = 0; trial < 200; ++trial) {
    AxisCommandTask task;
    task.setReferenceAxis(randomUnit(rng));
    task.setAuxiliaryRotation(randomRotation(rng));
    wbik::ConeInterval cone(2.5, 0.3, kPerStep);
    cone.setMaxSpeed(kUncapped);
    cone.bind(task);
    const Vector2d push = randomVector2(rng);
    for (int k = 0; k < 30; ++k)
      step(task, cone, push);
    const double before_angle = cone.displacementAngle();
    const double smaller = uniform(rng, 0.0, 1.0);
    cone.setMaxAngle(smaller);
    EXPECT_NEAR(cone.displacementAngle(), std::min(smaller, before_angle), 1e-12);
    step(task, cone, push);
    EXPECT_LE(angle(task.referenceAxis(), task.commandAxis()), smaller + 1e-12);
    const Vector3d held = cone.commandAxis();
    cone.setMaxAngle(3.0);
    EXPECT_EQ(cone.commandAxis(), held);
    cone.setMaxAngle(0.0);
    EXPECT_EQ(cone.commandAxis(), task.referenceAxis());
    step(task, cone, push);
    EXPECT_EQ(task.commandAxis(), task.referenceAxis());
  }
}

TEST(ConeInterval, InvalidSettingsThrowAndKeepThePreviousCone) {
  AxisCommandTask task;
  wbik::ConeInterval cone(0.3, 0.5, kPerStep);
  cone.setMaxSpeed(kUncapped);
  cone.bind(task);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(cone.setMaxAngle(-0.1), std::invalid_argument);
  EXPECT_THROW(cone.setMaxAngle(kPi + 1e-9), std::invalid_argument);
  EXPECT_THROW(cone.setMaxAngle(nan), std::invalid_argument);
  EXPECT_EQ(cone.maxAngle(), 0.3);
  EXPECT_THROW(cone.setRate(-0.5), std::invalid_argument);
  EXPECT_EQ(cone.stepWidth(), 0.5);
  EXPECT_THROW(wbik::ConeInterval(4.0, 0.1, kPerStep), std::invalid_argument);
  EXPECT_THROW(wbik::ConeInterval(0.1, nan, kPerStep), std::invalid_argument);
  EXPECT_NO_THROW(cone.setMaxAngle(kPi));
}

TEST(ConeInterval, QuadraticCostDecreasesAndEndsAtTheNearestRimPoint) {
  // H(a) = 1/2 |a - c|^2 of the command axis: dH/dw = a x (a - c) in the world, its aux x / y
  // components are the task gradient. Small steps lower H and end at the cone point closest to
  // c's direction: c itself inside the cone, else the rim point in the plane of a_ref and c.
  std::mt19937 rng(97);
  for (int trial = 0; trial < 200; ++trial) {
    AxisCommandTask task;
    const Vector3d reference = randomUnit(rng);
    task.setReferenceAxis(reference);
    const Vector3d c = randomUnit(rng) * uniform(rng, 0.5, 2.0);
    const double max_angle = uniform(rng, 0.05, 3.1);
    wbik::ConeInterval cone(max_angle, 0.5 / (1.0 + c.norm()), kPerStep);
    cone.setMaxSpeed(kUncapped);
    cone.bind(task);
    auto cost = [&](const Vector3d& a) { return 0.5 * (a - c).squaredNorm(); };
    double h = cost(task.referenceAxis());
    for (int k = 0; k < 3000; ++k) {
      const Vector3d a = cone.commandAxis();
      const Eigen::Matrix3d aux = auxiliaryAround(a, rng);
      task.setAuxiliaryRotation(aux);
      const Vector3d world_gradient = a.cross(a - c);
      step(task, cone, (aux * world_gradient).head<2>());
      const double h_next = cost(task.commandAxis());
      ASSERT_LE(h_next, h + 1e-14);
      h = h_next;
    }
    const double target_angle = angle(reference, c);
    Vector3d expected = c.normalized();
    if (target_angle > max_angle) {
      const Vector3d side = (c - c.dot(reference) * reference).normalized();
      expected = std::cos(max_angle) * reference + std::sin(max_angle) * side;
    }
    EXPECT_LE((cone.commandAxis() - expected).norm(), 1e-6) << "trial " << trial;
  }
}

TEST(ConeInterval, MaxStepAndSlowDownBandShapeTheRotation) {
  AxisCommandTask task;
  task.setReferenceAxis(Vector3d::UnitZ());
  task.setAuxiliaryRotation(Eigen::Matrix3d::Identity());
  const double max_angle = 0.6, band = 0.5, alpha = 0.1;
  wbik::ConeInterval cone(max_angle, alpha, kPerStep);
  cone.setMaxSpeed(kUncapped);
  cone.setMaxSpeed(0.05);
  cone.setSlowDownBand(band);
  cone.bind(task);
  // A constant gradient about aux y turns the axis toward +x, away from the reference.
  double previous = 0.05;
  for (int k = 0; k < 300; ++k) {
    const double before = cone.displacementAngle();
    step(task, cone, Vector2d(0.0, -1.0));
    const double taken = cone.displacementAngle() - before;
    const double expected =
        std::min(0.05, alpha * std::min(1.0, (max_angle - before) / (band * max_angle)));
    ASSERT_NEAR(taken, expected, 1e-12);
    ASSERT_LE(taken, previous + 1e-15);
    // The angle closes in on the rim geometrically, so it ends within rounding of it.
    ASSERT_LE(cone.displacementAngle(), max_angle + 1e-15);
    previous = taken;
  }
  EXPECT_LT(previous, 1e-6);
  EXPECT_NEAR(cone.commandAxis().y(), 0.0, 1e-15);
  EXPECT_GT(cone.commandAxis().x(), 0.0);
  // Back toward the reference: not slowed, only capped.
  const double before = cone.displacementAngle();
  step(task, cone, Vector2d(0.0, 1.0));
  EXPECT_NEAR(before - cone.displacementAngle(), 0.05, 1e-12);
}

TEST(ConeInterval, ResetAndNonFiniteGradients) {
  AxisCommandTask task;
  task.setReferenceAxis(Vector3d(0.0, 1.0, 1.0));
  wbik::ConeInterval cone(1.0, 0.2, kPerStep);
  cone.setMaxSpeed(kUncapped);
  cone.reset();  // unbound: nothing to do
  cone.apply(Vector2d(1.0, 1.0));
  cone.bind(task);
  step(task, cone, Vector2d(1.0, -2.0));
  ASSERT_GT(cone.displacementAngle(), 0.0);
  const Vector3d held = cone.commandAxis();
  step(task, cone, Vector2d(std::numeric_limits<double>::quiet_NaN(), 0.0));
  EXPECT_EQ(cone.commandAxis(), held);
  EXPECT_EQ(task.commandAxis(), held);
  cone.reset();
  EXPECT_EQ(cone.commandAxis(), task.referenceAxis());
  EXPECT_EQ(task.commandAxis(), task.referenceAxis());
}

}  // namespace
