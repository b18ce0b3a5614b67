// Per-task weights (Task::setWeight): where the tasks conflict and the solver damps them, the step
// repeated converges to the weighted least-squares compromise, computed here independently; where
// they can all be met, weights change nothing; weight 1 is the default bit for bit; bad weights
// are refused naming the task; no allocation.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "support/allocation_counter.hpp"
#include "support/arm_model.hpp"
#include "wbik/solver.hpp"
#include "wbik/tasks/position_task.hpp"

namespace {

// Two position tasks on the same frame with different targets: they cannot both be met.
struct TwoPulls {
  const wbik::Model model = wbik_test::makeArm(9);
  wbik::TaskSet tasks;
  wbik::PositionTask& toward_a = tasks.add<wbik::PositionTask>(model, "tip");
  wbik::PositionTask& toward_b = tasks.add<wbik::PositionTask>(model, "tip");
  wbik::Data data{model};
  Eigen::VectorXd q = Eigen::VectorXd::Constant(model.nq(), 0.3);
  Eigen::Vector3d a, b;

  TwoPulls() {
    a = tip() + Eigen::Vector3d(0.06, -0.02, 0.03);
    b = tip() + Eigen::Vector3d(-0.03, 0.05, -0.04);
    toward_a.setReference(a);
    toward_b.setReference(b);
  }
  Eigen::Vector3d tip() {
    wbik::forwardKinematics(model, data, q);
    return data.frame_pose[static_cast<std::size_t>(model.frameIndex("tip"))].translation();
  }
};

TEST(TaskWeight, ConflictingTasksSettleAtTheWeightedCompromise) {
  // min w_a |x - a|^2 + w_b |x - b|^2 over the tip position x: the weighted mean.
  for (const auto& [w_a, w_b] : {std::pair{1.0, 1.0}, {1.0, 4.0}, {9.0, 1.0}, {0.01, 1.0}}) {
    TwoPulls arm;
    wbik::Solver solver(arm.model, arm.tasks, nullptr);
    EXPECT_EQ(&arm.toward_a.setWeight(w_a), &arm.toward_a);
    arm.toward_b.setWeight(w_b);
    bool damped = false;
    for (int k = 0; k < 1500; ++k) {
      const wbik::SolverStatus status = solver.step(arm.data, arm.q, 0.01);
      ASSERT_TRUE(status.ok());
      damped |= status.damped;
    }
    EXPECT_TRUE(damped);
    const Eigen::Vector3d compromise = (w_a * arm.a + w_b * arm.b) / (w_a + w_b);
    EXPECT_LT((arm.tip() - compromise).norm(), 1e-6)
        << "weights " << w_a << ", " << w_b << ": tip " << arm.tip().transpose() << ", compromise "
        << compromise.transpose();
  }
}

TEST(TaskWeight, WeightOneIsTheDefaultBitForBit) {
  Eigen::VectorXd runs[2];
  for (int variant = 0; variant < 2; ++variant) {
    TwoPulls arm;
    wbik::Solver solver(arm.model, arm.tasks, nullptr);
    if (variant == 1) arm.toward_b.setWeight(3.0).setWeight(1.0);
    EXPECT_EQ(arm.toward_b.weight(), 1.0);
    for (int k = 0; k < 200; ++k)
      ASSERT_TRUE(solver.step(arm.data, arm.q, 0.01).ok());
    runs[variant] = arm.q;
  }
  EXPECT_EQ(runs[0], runs[1]);
}

TEST(TaskWeight, WeightsChangeNothingWhereTheTasksCanAllBeMet) {
  Eigen::VectorXd runs[2];
  for (int variant = 0; variant < 2; ++variant) {
    const wbik::Model model = wbik_test::makeArm(9);
    wbik::TaskSet tasks;
    auto& tip = tasks.add<wbik::PositionTask>(model, "tip");
    auto& middle = tasks.add<wbik::PositionTask>(model, "link4");
    if (variant == 1) tip.setWeight(50.0);
    wbik::Data data(model);
    Eigen::VectorXd q = Eigen::VectorXd::Constant(model.nq(), 0.3);
    wbik::forwardKinematics(model, data, q);
    tip.setReference(
        data.frame_pose[static_cast<std::size_t>(model.frameIndex("tip"))].translation() +
        Eigen::Vector3d(0.02, -0.01, 0.01));
    middle.setReference(
        data.frame_pose[static_cast<std::size_t>(model.frameIndex("link4"))].translation() +
        Eigen::Vector3d(-0.01, 0.0, 0.02));
    wbik::Solver solver(model, tasks, nullptr);
    for (int k = 0; k < 100; ++k) {
      const wbik::SolverStatus status = solver.step(data, q, 0.01);
      ASSERT_TRUE(status.ok());
      ASSERT_FALSE(status.damped) << "step " << k << ": " << status.min_singular_value;
    }
    runs[variant] = q;
  }
  EXPECT_EQ(runs[0], runs[1]);
}

TEST(TaskWeight, BadWeightsAreRefusedNamingTheTask) {
  TwoPulls arm;
  arm.toward_a.setWeight(2.0);
  for (double bad : {0.0, -1.0, 1e-7, 2e6, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    try {
      arm.toward_a.setWeight(bad);
      ADD_FAILURE() << "weight " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("task '" + arm.toward_a.name() + "'"), std::string::npos)
          << e.what();
    }
    EXPECT_EQ(arm.toward_a.weight(), 2.0);
  }
  EXPECT_NO_THROW(arm.toward_a.setWeight(wbik::Task::kMinWeight));
  EXPECT_NO_THROW(arm.toward_a.setWeight(wbik::Task::kMaxWeight));
}

TEST(TaskWeight, WeightedDampedStepsDoNotAllocate) {
  TwoPulls arm;
  wbik::Solver solver(arm.model, arm.tasks, nullptr);
  ASSERT_EQ(wbik_test::missedControlAllocations(), 0);
  wbik_test::AllocationScope scope;
  for (int k = 0; k < 300; ++k) {
    arm.toward_a.setWeight(k % 2 ? 0.5 : 2.0);
    const wbik::SolverStatus status = solver.step(arm.data, arm.q, 0.01);
    ASSERT_TRUE(status.ok());
    ASSERT_TRUE(status.damped);
  }
  EXPECT_EQ(scope.count(), 0);
}

}  // namespace
