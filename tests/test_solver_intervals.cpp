// The solver's side of the intervals: eq. 9 (the cost gradient mapped into task space with the
// J# the solver already has) and the loop gradient -> interval -> command -> inversion.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "support/arm_model.hpp"
#include "support/test_support.hpp"
#include "wbik/intervals/box_interval.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/solver.hpp"
#include "wbik/tasks/position_task.hpp"

namespace {

TEST(SolverIntervals, Equation9MatchesTheDerivativeOfTheCostAlongTaskDisplacements) {
  const wbik::Model model = wbik_test::makeArm(8);
  wbik::TaskSet tasks;
  auto& tip = tasks.add<wbik::PositionTask>(model, "tip");
  // An interval makes the solver compute dH/dx; a huge step width is irrelevant here.
  tasks.attachInterval<wbik::BoxInterval>(tip, Eigen::Vector3d::Constant(0.05), 1.0, 1e-3);
  const wbik::JointLimitCost cost(model);
  wbik::Solver solver(model, tasks, &cost);
  wbik::Data data(model);
  std::mt19937 rng(21);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q0 = wbik_test::randomConfiguration(model, rng, 0.05);
    wbik::forwardKinematics(model, data, q0);
    tip.setReference(
        data.frame_pose[static_cast<std::size_t>(model.frameIndex("tip"))].translation());
    Eigen::VectorXd q = q0;
    ASSERT_TRUE(solver.step(data, q, 1e-3).ok());
    const Eigen::Vector3d dHdx = solver.taskGradient().head<3>();
    // Directional derivative of H along the minimal joint motion of each task-space unit step.
    Eigen::Matrix3Xd J(3, model.nv());
    wbik::forwardKinematics(model, data, q0);
    wbik::pointJacobian(model, data, model.frameIndex("tip"), Eigen::Vector3d::Zero(), J);
    const Eigen::MatrixXd Winv = solver.inverseWeights().asDiagonal();
    const Eigen::MatrixXd Jpinv = Winv * J.transpose() * (J * Winv * J.transpose()).inverse();
    for (int k = 0; k < 3; ++k) {
      const Eigen::VectorXd dq = Jpinv.col(k);
      const double h = 1e-6;
      const double fd = (cost.value(q0 + h * dq) - cost.value(q0 - h * dq)) / (2.0 * h);
      EXPECT_NEAR(dHdx[k], fd, 1e-6 * (1.0 + std::abs(fd)));
    }
  }
}

TEST(SolverIntervals, TheCommandMovesDownhillInsideTheBoxAndTheCostFalls) {
  const wbik::Model model = wbik_test::makeArm(8);
  wbik::TaskSet fixed_tasks, free_tasks;
  auto& fixed = fixed_tasks.add<wbik::PositionTask>(model, "tip");
  auto& free = free_tasks.add<wbik::PositionTask>(model, "tip");
  auto& box = free_tasks.attachInterval<wbik::BoxInterval>(free, Eigen::Vector3d::Constant(0.03),
                                                           1.0, 0.01);
  const wbik::JointLimitCost cost(model);
  wbik::Solver fixed_solver(model, fixed_tasks, &cost), free_solver(model, free_tasks, &cost);
  wbik::Data data(model);
  std::mt19937 rng(4);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd start = wbik_test::randomConfiguration(model, rng, 0.1);
    wbik::forwardKinematics(model, data, start);
    const Eigen::Vector3d target =
        data.frame_pose[static_cast<std::size_t>(model.frameIndex("tip"))].translation();
    fixed.setReference(target);
    free.setReference(target);
    box.reset();
    Eigen::VectorXd qa = start, qb = start;
    for (int k = 0; k < 3000; ++k) {
      ASSERT_TRUE(fixed_solver.step(data, qa, 0.01).ok());
      ASSERT_TRUE(free_solver.step(data, qb, 0.01).ok());
    }
    // Inside its interval the tip trades position for cost: clearly lower than exact tracking,
    // by a margin an interval that never moved could not meet.
    std::printf("trial %d: cost exact %.6f, with the box %.6f, largest |x_disp| %.6f\n", trial,
                cost.value(qa), cost.value(qb), box.displacement().cwiseAbs().maxCoeff());
    // Measured: 3.0 % to 9.3 % lower, and every trial's command on an edge of its box.
    EXPECT_LT(cost.value(qb), 0.99 * cost.value(qa));
    EXPECT_GT(box.displacement().cwiseAbs().maxCoeff(), 0.99 * 0.03);
    EXPECT_LE(box.displacement().cwiseAbs().maxCoeff(), 0.03 + 1e-12);
    wbik::forwardKinematics(model, data, qb);
    const Eigen::Vector3d reached =
        data.frame_pose[static_cast<std::size_t>(model.frameIndex("tip"))].translation();
    EXPECT_LE(((reached - target).cwiseAbs().array() - 0.03).maxCoeff(), 1e-4);
  }
}

TEST(SolverIntervals, AnAsymmetricBoxKeepsTheCommandBetweenItsOwnLimits) {
  // Limits of different size on the two sides of every axis, wide on one side and narrow on the
  // other, both ways round: a bound taken from the wrong side shows as a command outside.
  const wbik::Model model = wbik_test::makeArm(8);
  wbik::TaskSet tasks;
  auto& tip = tasks.add<wbik::PositionTask>(model, "tip");
  const Eigen::Vector3d lower(-0.04, -0.005, -0.03), upper(0.005, 0.04, 0.01);
  auto& box = tasks.attachInterval<wbik::BoxInterval>(tip, lower, upper, 1.0, 0.01);
  const wbik::JointLimitCost cost(model);
  wbik::Solver solver(model, tasks, &cost);
  wbik::Data data(model);
  std::mt19937 rng(9);
  Eigen::Vector3d lowest = Eigen::Vector3d::Zero(), highest = Eigen::Vector3d::Zero();
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd start = wbik_test::randomConfiguration(model, rng, 0.1);
    wbik::forwardKinematics(model, data, start);
    tip.setReference(
        data.frame_pose[static_cast<std::size_t>(model.frameIndex("tip"))].translation());
    box.reset();
    Eigen::VectorXd q = start;
    for (int k = 0; k < 3000; ++k) {
      ASSERT_TRUE(solver.step(data, q, 0.01).ok());
      lowest = lowest.cwiseMin(box.displacement());
      highest = highest.cwiseMax(box.displacement());
    }
  }
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE("axis " + std::to_string(i));
    EXPECT_GE(lowest[i], lower[i]);
    EXPECT_LE(highest[i], upper[i]);
  }
  std::printf("lowest %g %g %g, highest %g %g %g\n", lowest[0], lowest[1], lowest[2], highest[0],
              highest[1], highest[2]);
  // The cost drove the command to both ends of some axis: the limits were exercised.
  EXPECT_LE((lowest - lower).cwiseQuotient(-lower).minCoeff(), 0.01);
  EXPECT_LE((upper - highest).cwiseQuotient(upper).minCoeff(), 0.01);
}

}  // namespace
