// BoxInterval (Fig. 4-5, eq. 10): per-axis clipping of the displacement, exact tracking at zero
// size, run-time resizing, a moving reference, the optional step shaping and real-time use.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>

#include "support/command_tasks.hpp"
#include "support/per_step_units.hpp"
#include "wbik/intervals/box_interval.hpp"
#include "wbik/model_builder.hpp"
#include "wbik/task_set.hpp"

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
/// Half-sizes with some axes zero (planes, lines, points) and a random scale per axis.
VectorXd randomHalfSizes(std::mt19937& rng, int n) {
  VectorXd h(n);
  for (int i = 0; i < n; ++i)
    h[i] = uniform(rng, 0.0, 1.0) < 0.2 ? 0.0 : uniform(rng, 0.01, 1.0);
  return h;
}

bool sameBits(const VectorXd& a, const VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

bool insideBox(const VectorXd& x, const VectorXd& lower, const VectorXd& upper, double tol) {
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (x[i] < lower[i] - tol || x[i] > upper[i] + tol) return false;
  return true;
}

/// The solver's order of calls for one step: command := reference, then the interval.
void step(VectorCommandTask& task, wbik::Interval& interval, const VectorXd& gradient) {
  task.resetCommand();
  interval.apply(gradient);
}

TEST(BoxInterval, BindRejectsAxisTasksAndWrongSizes) {
  AxisCommandTask axis;
  VectorCommandTask three(3), two(2);
  wbik::BoxInterval box(Eigen::Vector3d(0.1, 0.2, 0.3), 0.5, kPerStep);
  box.setMaxSpeed(kUncapped);
  EXPECT_THROW(box.bind(axis), std::invalid_argument);
  EXPECT_THROW(box.bind(two), std::invalid_argument);
  EXPECT_NO_THROW(box.bind(three));
  EXPECT_EQ(box.displacement(), VectorXd::Zero(3));
}

TEST(BoxInterval, ClipsEachAxisOnItsOwnAsInFigure5) {
  VectorCommandTask task(2);
  wbik::BoxInterval box(Eigen::Vector2d(1.0, 1.0), 1.0, kPerStep);
  box.setMaxSpeed(kUncapped);
  box.bind(task);
  // Upper diagram: from (0.5, 0.8) a step of (0.2, 0.5) exceeds only the y limit, so x keeps
  // its full step and y stops at the edge.
  step(task, box, Eigen::Vector2d(-0.5, -0.8));
  step(task, box, Eigen::Vector2d(-0.2, -0.5));
  EXPECT_NEAR(box.displacement()[0], 0.7, 1e-15);
  EXPECT_EQ(box.displacement()[1], 1.0);
  // Lower diagram: a step exceeding both limits ends in the corner.
  step(task, box, Eigen::Vector2d(-0.8, -0.5));
  EXPECT_EQ(box.displacement(), Eigen::Vector2d(1.0, 1.0));
  // Along the edge, the free axis still follows the gradient.
  step(task, box, Eigen::Vector2d(0.25, -3.0));
  EXPECT_EQ(box.displacement(), Eigen::Vector2d(0.75, 1.0));
}

TEST(BoxInterval, RandomStepsStayInsideAndNeverTurnMoreThan90Degrees) {
  std::mt19937 rng(4);
  int clipped_steps = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 6;
    VectorCommandTask task(n);
    task.setReference(uniformVector(rng, n, -2.0, 2.0));
    const VectorXd half = randomHalfSizes(rng, n);
    const double alpha = uniform(rng, 0.01, 2.0);
    wbik::BoxInterval box(half, alpha, kPerStep);
    box.setMaxSpeed(kUncapped);
    box.bind(task);
    for (int k = 0; k < 40; ++k) {
      const VectorXd gradient =
          uniformVector(rng, n, -1.0, 1.0) * std::pow(10.0, uniform(rng, -3, 0));
      const VectorXd before = box.displacement();
      step(task, box, gradient);
      const VectorXd unclipped = -alpha * gradient;  // eq. 10
      const VectorXd taken = box.displacement() - before;
      ASSERT_TRUE(insideBox(box.displacement(), -half, half, 1e-12));
      ASSERT_GE(taken.dot(unclipped), 0.0);
      ASSERT_LE(taken.norm(), unclipped.norm() * (1 + 1e-12) + 1e-15);
      // The clipped point is the box point nearest to the unclipped one (Fig. 5's rule).
      const VectorXd target = before + unclipped;
      for (int probe = 0; probe < 5; ++probe) {
        const VectorXd other = half.cwiseProduct(uniformVector(rng, n, -1.0, 1.0));
        ASSERT_LE((target - box.displacement()).norm(), (target - other).norm() + 1e-12);
      }
      if ((taken - unclipped).norm() > 1e-12) ++clipped_steps;
      ASSERT_EQ(task.command(), task.reference() + box.displacement());
    }
  }
  EXPECT_GT(clipped_steps, 1000);  // the property was exercised at the boundary
}

TEST(BoxInterval, AsymmetricLimitsHoldOnEveryAxis) {
  std::mt19937 rng(41);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 4;
    const VectorXd lower = -uniformVector(rng, n, 0.0, 0.5),
                   upper = uniformVector(rng, n, 0.0, 2.0);
    VectorCommandTask task(n);
    wbik::BoxInterval box(lower, upper, uniform(rng, 0.1, 3.0), kPerStep);
    box.setMaxSpeed(kUncapped);
    box.bind(task);
    for (int k = 0; k < 30; ++k) {
      const VectorXd before = box.displacement();
      const VectorXd gradient = uniformVector(rng, n, -1.0, 1.0);
      step(task, box, gradient);
      ASSERT_TRUE(insideBox(box.displacement(), lower, upper, 0.0));
      ASSERT_GE((box.displacement() - before).dot(-gradient), 0.0);
    }
  }
}

TEST(BoxInterval, ZeroSizeGivesTheReferenceBitForBit) {
  std::mt19937 rng(7);
  VectorCommandTask with(4), without(4);
  wbik::BoxInterval box(VectorXd::Zero(4), 1.5, kPerStep);
  box.setMaxSpeed(kUncapped);
  box.bind(with);
  for (int k = 0; k < 500; ++k) {
    VectorXd reference = uniformVector(rng, 4, -3.0, 3.0);
    reference[k % 4] = k % 8 < 4 ? -0.0 : 1e-310;  // signed zero and a subnormal survive too
    with.setReference(reference);
    without.setReference(reference);
    without.resetCommand();
    step(with, box, uniformVector(rng, 4, -1e3, 1e3));
    ASSERT_TRUE(sameBits(with.command(), without.command()));
    ASSERT_EQ(box.displacement().cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(BoxInterval, ZeroExtentAxesGiveAPlaneAndALine) {
  std::mt19937 rng(8);
  VectorCommandTask task(3);
  wbik::BoxInterval plane(Eigen::Vector3d(0.5, 0.5, 0.0), 0.3, kPerStep);
  plane.setMaxSpeed(kUncapped);
  plane.bind(task);
  for (int k = 0; k < 200; ++k)
    step(task, plane, uniformVector(rng, 3, -1.0, 1.0));
  EXPECT_EQ(plane.displacement()[2], 0.0);
  EXPECT_GT(plane.displacement().head<2>().norm(), 0.0);
  wbik::BoxInterval line(Eigen::Vector3d(0.0, 0.5, 0.0), 0.3, kPerStep);
  line.setMaxSpeed(kUncapped);
  line.bind(task);
  for (int k = 0; k < 200; ++k)
    step(task, line, uniformVector(rng, 3, -1.0, 1.0));
  EXPECT_EQ(line.displacement()[0], 0.0);
  EXPECT_EQ(line.displacement()[2], 0.0);
  EXPECT_NE(line.displacement()[1], 0.0);
}

TEST(BoxInterval, ResizingMidMotionIsInsideAfterOneApply) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    VectorCommandTask task(3);
    wbik::BoxInterval box(Eigen::Vector3d::Constant(1.0), 0.5, kPerStep);
    box.setMaxSpeed(kUncapped);
    box.bind(task);
    const VectorXd push = uniformVector(rng, 3, -1.0, 1.0);
    for (int k = 0; k < 20; ++k)
      step(task, box, push);  // drive it to a face or corner
    // Shrink: the setter already holds the displacement inside, the next apply keeps it there.
    const VectorXd small = randomHalfSizes(rng, 3) * 0.3;
    box.setHalfSizes(small);
    EXPECT_TRUE(insideBox(box.displacement(), -small, small, 0.0));
    step(task, box, push);
    EXPECT_TRUE(insideBox(box.displacement(), -small, small, 0.0));
    EXPECT_TRUE(insideBox(task.command() - task.reference(), -small, small, 1e-15));
    // Grow: the displacement is not moved by the setter, the next steps use the room.
    const VectorXd before = box.displacement();
    box.setHalfSizes(Eigen::Vector3d::Constant(2.0));
    EXPECT_EQ(box.displacement(), before);
    step(task, box, push);
    EXPECT_TRUE(insideBox(box.displacement(), VectorXd::Constant(3, -2.0),
                          VectorXd::Constant(3, 2.0), 0.0));
    // Zero: exact tracking from the next step on.
    box.setHalfSizes(Eigen::Vector3d::Zero());
    step(task, box, push);
    EXPECT_TRUE(sameBits(task.command(), task.reference()));
  }
}

TEST(BoxInterval, AMovingReferenceDragsTheBox) {
  std::mt19937 rng(12);
  VectorCommandTask task(3);
  const Eigen::Vector3d half(0.1, 0.2, 0.05);
  wbik::BoxInterval box(half, 0.02, kPerStep);
  box.setMaxSpeed(kUncapped);
  box.bind(task);
  const Eigen::Vector3d push(1.0, -1.0, 0.5);
  for (int k = 0; k < 300; ++k) {
    const double t = 0.01 * k;
    task.setReference(Eigen::Vector3d(std::sin(t), 2.0 * t, std::cos(3.0 * t)));
    const VectorXd before = box.displacement();
    step(task, box, k < 150 ? VectorXd(push) : VectorXd::Zero(3));
    const VectorXd relative = task.command() - task.reference();
    ASSERT_TRUE(insideBox(relative, -half, half, 1e-12));
    // Without a gradient the command keeps its offset from the moving reference.
    if (k >= 150) {
      ASSERT_EQ(box.displacement(), before);
    }
  }
  // After 150 pushes it sits in the corner the gradient points away from.
  EXPECT_TRUE(box.displacement().isApprox(Eigen::Vector3d(-0.1, 0.2, -0.05), 1e-15));
}

TEST(BoxInterval, InvalidSettingsThrowAndKeepThePreviousBox) {
  VectorCommandTask task(2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  wbik::BoxInterval box(Eigen::Vector2d(0.3, 0.4), 0.5, kPerStep);
  box.setMaxSpeed(kUncapped);
  box.bind(task);
  EXPECT_THROW(box.setHalfSizes(Eigen::Vector2d(-0.1, 0.4)), std::invalid_argument);
  EXPECT_THROW(box.setHalfSizes(Eigen::Vector2d(nan, 0.4)), std::invalid_argument);
  EXPECT_THROW(box.setHalfSizes(Eigen::Vector3d(0.1, 0.1, 0.1)), std::invalid_argument);
  EXPECT_THROW(box.setLimits(Eigen::Vector2d(0.1, -0.1), Eigen::Vector2d(0.2, 0.2)),
               std::invalid_argument);
  EXPECT_THROW(box.setLimits(Eigen::Vector2d(-0.1, -0.1), Eigen::Vector2d(0.2, -0.05)),
               std::invalid_argument);
  EXPECT_THROW(box.setLimits(Eigen::Vector2d(-0.1, -0.1), Eigen::Vector3d(0.2, 0.2, 0.2)),
               std::invalid_argument);
  EXPECT_EQ(box.upperLimits(), Eigen::Vector2d(0.3, 0.4));
  EXPECT_EQ(box.lowerLimits(), Eigen::Vector2d(-0.3, -0.4));
  EXPECT_THROW(box.setRate(-1.0), std::invalid_argument);
  EXPECT_THROW(box.setRate(nan), std::invalid_argument);
  EXPECT_THROW(box.setRate(std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_EQ(box.stepWidth(), 0.5);
  EXPECT_THROW(box.setMaxSpeed(0.0), std::invalid_argument);
  EXPECT_THROW(box.setMaxSpeed(nan), std::invalid_argument);
  EXPECT_EQ(box.maxStep(), std::numeric_limits<double>::infinity());
  EXPECT_THROW(box.setSlowDownBand(1.5), std::invalid_argument);
  EXPECT_THROW(box.setSlowDownBand(-0.1), std::invalid_argument);
  EXPECT_EQ(box.slowDownBand(), 0.0);
  EXPECT_THROW(wbik::BoxInterval(Eigen::Vector2d(-1.0, 1.0), 0.1, kPerStep), std::invalid_argument);
  EXPECT_THROW(wbik::BoxInterval(Eigen::Vector2d(1.0, 1.0), -0.1, kPerStep), std::invalid_argument);
  // The box still works as before.
  step(task, box, Eigen::Vector2d(-10.0, 10.0));
  EXPECT_EQ(box.displacement(), Eigen::Vector2d(0.3, -0.4));
}

TEST(BoxInterval, InfiniteHalfSizeLeavesAnAxisFree) {
  VectorCommandTask task(2);
  const double inf = std::numeric_limits<double>::infinity();
  wbik::BoxInterval box(Eigen::Vector2d(inf, 0.1), 1.0, kPerStep);
  box.setMaxSpeed(kUncapped);
  box.setSlowDownBand(0.5);
  box.bind(task);
  for (int k = 0; k < 10; ++k)
    step(task, box, Eigen::Vector2d(-1.0, -1.0));
  EXPECT_EQ(box.displacement()[0], 10.0);  // no band on an unbounded side
  EXPECT_LE(box.displacement()[1], 0.1);
  EXPECT_TRUE(task.command().allFinite());
}

TEST(BoxInterval, MaxStepCapsEachStepAndKeepsItsDirection) {
  std::mt19937 rng(13);
  VectorCommandTask task(3);
  wbik::BoxInterval box(Eigen::Vector3d::Constant(10.0), 1.0, kPerStep);
  box.setMaxSpeed(kUncapped);
  box.setMaxSpeed(0.05);
  box.bind(task);
  for (int k = 0; k < 300; ++k) {
    const VectorXd gradient = uniformVector(rng, 3, -1.0, 1.0);
    const VectorXd before = box.displacement();
    step(task, box, gradient);
    const VectorXd taken = box.displacement() - before;
    ASSERT_LE(taken.norm(), 0.05 * (1 + 1e-12));
    ASSERT_NEAR(taken.normalized().dot(-gradient.normalized()), 1.0, 1e-12);
  }
}

TEST(BoxInterval, SlowDownBandStopsTheStepSmoothlyAtTheBoundary) {
  VectorCommandTask task(2);
  const double half = 1.0, band = 0.2, alpha = 0.05;
  wbik::BoxInterval box(Eigen::Vector2d(half, half), alpha, kPerStep);
  box.setMaxSpeed(kUncapped);
  box.setSlowDownBand(band);
  box.bind(task);
  double previous_step = alpha;
  for (int k = 0; k < 400; ++k) {
    const double before = box.displacement()[0];
    step(task, box, Eigen::Vector2d(-1.0, 1.0));
    const double taken = box.displacement()[0] - before;
    const double remaining = half - before;
    // Outside the band the full eq. 10 step, inside it that step scaled by remaining / band.
    const double expected = alpha * std::min(1.0, remaining / (band * half));
    ASSERT_NEAR(taken, expected, 1e-15);
    ASSERT_LE(taken, previous_step + 1e-15);  // the speed only decreases
    ASSERT_LT(box.displacement()[0], half);   // the boundary is approached, never hit
    previous_step = taken;
  }
  EXPECT_LT(previous_step, 1e-6);
  // The same band on the lower side of axis 1.
  EXPECT_GT(box.displacement()[1], -half);
  EXPECT_LT(box.displacement()[1], -half + 1e-6);
  // Moving away from the boundary is not slowed.
  const double before = box.displacement()[0];
  step(task, box, Eigen::Vector2d(1.0, 0.0));
  EXPECT_NEAR(box.displacement()[0], before - alpha, 1e-15);
}

TEST(BoxInterval, SlowDownBandOfAnAsymmetricBoxUsesTheExtentOfEachSide) {
  // Axis 0 falls toward a lower limit 4x as far as its upper one, axis 1 rises toward an upper
  // limit 4x as far as its lower one: each band is a fraction of the side the step goes to.
  VectorCommandTask task(2);
  const Eigen::Vector2d lower(-1.0, -0.25), upper(0.25, 1.0);
  const double band = 0.2, alpha = 0.05;
  wbik::BoxInterval box(lower, upper, alpha, kPerStep);
  box.setMaxSpeed(kUncapped);
  box.setSlowDownBand(band);
  box.bind(task);
  for (int k = 0; k < 400; ++k) {
    const Eigen::Vector2d before = box.displacement();
    step(task, box, Eigen::Vector2d(1.0, -1.0));  // eq. 10: the step is -alpha * gradient
    const Eigen::Vector2d taken = box.displacement() - before;
    ASSERT_NEAR(taken[0], -alpha * std::min(1.0, (before[0] - lower[0]) / (band * -lower[0])),
                1e-15);
    ASSERT_NEAR(taken[1], alpha * std::min(1.0, (upper[1] - before[1]) / (band * upper[1])), 1e-15);
  }
  EXPECT_LT(box.displacement()[0], lower[0] + 1e-6);
  EXPECT_GT(box.displacement()[1], upper[1] - 1e-6);
}

TEST(BoxInterval, QuadraticCostDecreasesAlongClippedSteps) {
  // H(x) = 1/2 (x - c)^T Q (x - c) of the command x; with alpha * lambda_max(Q) < 2 each clipped
  // step must lower H, and the iteration ends at the box-constrained minimum (KKT conditions).
  std::mt19937 rng(17);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 5;
    const Eigen::MatrixXd A =
        Eigen::MatrixXd::NullaryExpr(n, n, [&] { return uniform(rng, -1, 1); });
    const Eigen::MatrixXd Q = A * A.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    const double lambda_max = Q.selfadjointView<Eigen::Lower>().eigenvalues().maxCoeff();
    const VectorXd center = uniformVector(rng, n, -2.0, 2.0);
    const VectorXd half = randomHalfSizes(rng, n);
    VectorCommandTask task(n);
    task.setReference(uniformVector(rng, n, -1.0, 1.0));
    task.resetCommand();
    wbik::BoxInterval box(half, 0.9 / lambda_max, kPerStep);
    box.setMaxSpeed(kUncapped);
    box.bind(task);
    auto cost = [&](const VectorXd& x) { return 0.5 * (x - center).dot(Q * (x - center)); };
    double h = cost(task.reference());
    for (int k = 0; k < 3000; ++k) {
      const VectorXd gradient = Q * (task.command() - center);
      step(task, box, gradient);
      const double h_next = cost(task.command());
      ASSERT_LE(h_next, h + 1e-12 * (1 + std::abs(h)));
      h = h_next;
    }
    const VectorXd gradient = Q * (task.command() - center);
    for (int i = 0; i < n; ++i) {
      const double d = box.displacement()[i];
      if (d < half[i] - 1e-9 && d > -half[i] + 1e-9) {
        EXPECT_NEAR(gradient[i], 0.0, 1e-6);  // interior: stationary
      } else if (half[i] > 0 && d > 0) {
        EXPECT_LE(gradient[i], 1e-6);  // on the upper face the gradient pushes outward
      } else if (half[i] > 0) {
        EXPECT_GE(gradient[i], -1e-6);
      }
    }
  }
}

TEST(BoxInterval, UsesOnlyTheCommandRowsAndIgnoresNonFiniteGradients) {
  VectorCommandTask task(2, 4);  // two extra rows after the command
  wbik::BoxInterval box(Eigen::Vector2d(1.0, 1.0), 0.5, kPerStep);
  box.setMaxSpeed(kUncapped);
  box.bind(task);
  step(task, box, Eigen::Vector4d(0.2, -0.4, 100.0, -100.0));
  EXPECT_EQ(box.displacement(), Eigen::Vector2d(-0.1, 0.2));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  step(task, box, Eigen::Vector4d(nan, 0.4, 0.0, 0.0));
  EXPECT_EQ(box.displacement(), Eigen::Vector2d(-0.1, 0.2));
  EXPECT_EQ(task.command(), task.reference() + box.displacement());
}

TEST(BoxInterval, ResetReturnsToTheReference) {
  VectorCommandTask task(2);
  task.setReference(Eigen::Vector2d(1.0, -2.0));
  wbik::BoxInterval box(Eigen::Vector2d(1.0, 1.0), 0.5, kPerStep);
  box.setMaxSpeed(kUncapped);
  box.reset();  // unbound: nothing to do, no throw
  box.bind(task);
  step(task, box, Eigen::Vector2d(1.0, 1.0));
  ASSERT_NE(task.command(), task.reference());
  box.reset();
  EXPECT_EQ(box.displacement(), VectorXd::Zero(2));
  EXPECT_EQ(task.command(), task.reference());
}

TEST(BoxInterval, UnboundApplyDoesNothing) {
  wbik::BoxInterval box(Eigen::Vector2d(1.0, 1.0), 0.5, kPerStep);
  box.setMaxSpeed(kUncapped);
  box.apply(Eigen::Vector2d(1.0, 1.0));
  EXPECT_EQ(box.displacement().size(), 0);
}

TEST(BoxInterval, AttachesToATaskInATaskSet) {
  wbik::TaskSet set;
  auto& first = set.add<VectorCommandTask>(2);
  auto& second = set.add<VectorCommandTask>(3);
  second.setReference(Eigen::Vector3d(1.0, 2.0, 3.0));
  auto& box =
      set.attachInterval<wbik::BoxInterval>(second, Eigen::Vector3d(0.1, 0.1, 0.0), 0.5, kPerStep);
  EXPECT_THROW(
      set.attachInterval<wbik::BoxInterval>(first, Eigen::Vector3d(0.1, 0.1, 0.1), 0.5, kPerStep),
      std::invalid_argument);
  // A one-joint model: the dummy tasks read neither model nor data, TaskSet::update() needs them.
  wbik::ModelBuilder builder;
  builder.addLink({"base"}).addLink({"link"});
  wbik::JointSpec joint;
  joint.name = "joint";
  joint.type = wbik::JointType::Revolute;
  joint.parent = "base";
  joint.child = "link";
  joint.axis = Eigen::Vector3d::UnitZ();
  joint.lower = -1.0;
  joint.upper = 1.0;
  builder.addJoint(joint);
  const wbik::Model model = builder.build();
  const wbik::Data data(model);
  Eigen::MatrixXd jacobian(set.maxDim(), model.nv());
  set.update(model, data, jacobian);
  set.resetCommands();
  Eigen::VectorXd gradient(5);
  gradient << 7.0, 7.0, 0.1, -0.1, 0.1;
  set.applyIntervals(gradient);
  EXPECT_EQ(box.displacement(), Eigen::Vector3d(-0.05, 0.05, 0.0));
  EXPECT_EQ(second.command(), Eigen::Vector3d(0.95, 2.05, 3.0));
  EXPECT_EQ(first.command(), first.reference());
}

}  // namespace
