// After construction, Solver::step and Solver::solve make no heap allocation.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "pouring_scenario.hpp"
#include "support/allocation_counter.hpp"
#include "support/arm_model.hpp"
#include "support/test_support.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/solver.hpp"
#include "wbik/tasks/position_task.hpp"

namespace {

TEST(SolverAllocation, TheCounterSeesAllocations) {
  wbik_test::AllocationScope scope;
  std::vector<double>* v = new std::vector<double>(100, 1.0);
  EXPECT_GT(scope.count(), 0);
  delete v;
  if (wbik_test::countsMalloc()) {
    wbik_test::AllocationScope eigen_scope;
    Eigen::VectorXd w = Eigen::VectorXd::Random(100);  // Eigen calls malloc itself
    EXPECT_GT(eigen_scope.count(), 0);
    EXPECT_TRUE(w.allFinite());
  }
}

TEST(SolverAllocation, StepAndSolveDoNotAllocate) {
  const wbik::Model model = wbik_test::makeArm(12);
  wbik::TaskSet tasks;
  auto& a = tasks.add<wbik::PositionTask>(model, "tip");
  auto& b = tasks.add<wbik::PositionTask>(model, "link5");
  const wbik::JointLimitCost cost(model);
  wbik::Solver solver(model, tasks, &cost);
  solver.setHeldOut({"j3"});
  wbik::Data data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(model.nv(), 0.1);
  Eigen::VectorXd held = Eigen::VectorXd::Zero(model.nv());
  held[3] = 0.2;
  Eigen::VectorXd qdot(model.nv());
  Eigen::MatrixXd J = Eigen::MatrixXd::Random(4, model.nv());
  Eigen::VectorXd xdot = Eigen::VectorXd::Ones(4), g = Eigen::VectorXd::Ones(model.nv());
  a.setReference(Eigen::Vector3d(0.8, 0.3, 0.2));
  b.setReference(Eigen::Vector3d(0.6, 0.1, 0.0));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  ASSERT_EQ(wbik_test::missedControlAllocations(), 0)
      << "the counter must count, or a zero proves nothing";
  wbik_test::AllocationScope scope;
  for (int k = 0; k < 500; ++k) {
    a.setReference(Eigen::Vector3d(0.8 + 0.1 * u(rng), 0.3, 0.2));
    b.setActive(k % 7 != 0);  // switching tasks on and off changes the row count
    ASSERT_TRUE(solver.step(data, q, 1e-3, held).ok());
    ASSERT_TRUE(solver.step(data, q, 1e-3).ok());
    ASSERT_TRUE(solver.solve(J, xdot, g, qdot).ok());
  }
  EXPECT_EQ(scope.count(), 0);
}

TEST(SolverAllocation, ThePouringExampleStepDoesNotAllocate) {
  // Scenario::step sets the inclination reference every step: setReference(double) writes it in
  // place (a VectorXd::Constant(1, phi) argument used to cost one malloc a step).
  const wbik::Model model = wbik::pouring::makeModel(wbik_test::modelPath("asimo21.urdf"));
  wbik::pouring::Settings settings;
  for (const wbik::pouring::Intervals& intervals : wbik::pouring::paperCases()) {
    wbik::pouring::Scenario scenario(model, intervals, settings);
    wbik_test::AllocationScope scope;
    for (int k = 0; k < 2000; ++k)  // settle, start pouring, past the pole
      ASSERT_TRUE(scenario.step().ok());
    EXPECT_EQ(scope.count(), 0);
  }
}

TEST(SolverAllocation, PerStepSettersDoNotAllocate) {
  const wbik::Model model = wbik_test::makeArm(6);
  wbik::TaskSet tasks;
  auto& a = tasks.add<wbik::PositionTask>(model, "tip");
  auto& x = tasks.add<wbik::PositionTask>(model, "link3", Eigen::Vector3d::Zero(), "",
                                          wbik::Axes({wbik::Axis::X}));
  Eigen::VectorXd v = Eigen::VectorXd::Ones(3);
  wbik_test::AllocationScope scope;
  for (int k = 0; k < 100; ++k) {
    a.setReference(Eigen::Vector3d(0.1 * k, 0.2, 0.3));
    a.setReference(2.0 * v + Eigen::VectorXd::Constant(3, 0.5 * k));
    a.setReference(v.head(3));
    a.setCommand(Eigen::Vector3d::UnitX());
    x.setReference(0.01 * k);
    x.setReference(Eigen::VectorXd::Constant(1, 0.3));
  }
  EXPECT_EQ(scope.count(), 0);
}

// Far targets, tight acceleration limits and a start on a limit: steps that saturate
// coordinates and scale the task, still without an allocation.
TEST(SolverAllocation, StepsWithSaturationDoNotAllocate) {
  const wbik::Model model = wbik_test::makeArm(12);
  wbik::TaskSet tasks;
  auto& a = tasks.add<wbik::PositionTask>(model, "tip");
  auto& b = tasks.add<wbik::PositionTask>(model, "link5");
  const wbik::JointLimitCost cost(model);
  wbik::SolverOptions options;
  options.acceleration_limits = Eigen::VectorXd::Constant(model.nv(), 50.0);
  options.position_margin = 0.01;
  wbik::Solver solver(model, tasks, &cost, options);
  wbik::Data data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(model.nv(), 0.1);
  q[2] = model.upperLimits()[2] - 0.01;
  int saturated = 0, scaled = 0;
  wbik_test::AllocationScope scope;
  for (int k = 0; k < 500; ++k) {
    a.setReference(Eigen::Vector3d(k % 100 < 50 ? 3.0 : -3.0, 0.5, 0.2));
    b.setReference(Eigen::Vector3d(0.0, k % 60 < 30 ? 2.0 : -2.0, 0.0));
    const wbik::SolverStatus status = solver.step(data, q, 1e-3);
    ASSERT_TRUE(status.ok());
    saturated += status.saturation.active();
    scaled += status.saturation.task_scale < 1.0;
  }
  EXPECT_EQ(scope.count(), 0);
  EXPECT_GT(saturated, 250);
  EXPECT_GT(scaled, 100);
}

}  // namespace
