// Per-task gains (Task::setGain): a task with gain g removes that fraction of its error per step
// to first order while the others keep the solver's gain; an unset gain is the solver's, bit for
// bit; bad gains are refused naming the task; no allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "support/allocation_counter.hpp"
#include "support/arm_model.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/solver.hpp"
#include "wbik/tasks/position_task.hpp"

namespace {

struct TwoTargets {
  const wbik::Model model = wbik_test::makeArm(9);
  wbik::TaskSet tasks;
  wbik::PositionTask& tip = tasks.add<wbik::PositionTask>(model, "tip");
  wbik::PositionTask& middle = tasks.add<wbik::PositionTask>(model, "link4");
  wbik::Data data{model};
  Eigen::VectorXd q = Eigen::VectorXd::Constant(model.nq(), 0.3);

  Eigen::Vector3d position(const char* frame) {
    wbik::forwardKinematics(model, data, q);
    return data.frame_pose[static_cast<std::size_t>(model.frameIndex(frame))].translation();
  }
  /// Both targets `offset` away from where the frames are now.
  void setTargets(double offset) {
    tip.setReference(position("tip") + Eigen::Vector3d(offset, -offset, 0.5 * offset));
    middle.setReference(position("link4") + Eigen::Vector3d(-offset, 0.0, offset));
  }
  double tipError() { return (tip.reference() - position("tip")).norm(); }
  double middleError() { return (middle.reference() - position("link4")).norm(); }
};

TEST(TaskGain, ATaskRemovesItsOwnFractionOfTheErrorPerStep) {
  for (double solver_gain : {1.0, 0.5}) {
    for (double tip_gain : {0.2, 0.7}) {
      TwoTargets arm;
      wbik::SolverOptions options;
      options.gain = solver_gain;
      wbik::Solver solver(arm.model, arm.tasks, nullptr, options);
      EXPECT_EQ(&arm.tip.setGain(tip_gain), &arm.tip);
      EXPECT_EQ(arm.tip.gain(), tip_gain);
      EXPECT_EQ(arm.middle.gain(), 0.0);
      arm.setTargets(1e-6);  // small enough for the second-order rest to stay below 1e-3
      for (int k = 0; k < 3; ++k) {
        const double tip_before = arm.tipError(), middle_before = arm.middleError();
        const wbik::SolverStatus status = solver.step(arm.data, arm.q, 0.01);
        ASSERT_TRUE(status.ok());
        ASSERT_FALSE(status.saturation.active());
        ASSERT_FALSE(status.damped) << status.min_singular_value;
        // To first order the error becomes (1 - gain) times itself; the rest is O(error^2).
        EXPECT_NEAR(arm.tipError() / tip_before, 1.0 - tip_gain, 1e-3)
            << "solver gain " << solver_gain << ", step " << k;
        // (At gain 1 the error after the first step is the second-order rest alone.)
        if (solver_gain < 1.0 || k == 0) {
          EXPECT_NEAR(arm.middleError() / middle_before, 1.0 - solver_gain, 1e-3)
              << "solver gain " << solver_gain << ", step " << k;
        }
      }
    }
  }
}

TEST(TaskGain, AnUnsetGainIsTheSolversBitForBit) {
  Eigen::VectorXd runs[3];
  for (int variant = 0; variant < 3; ++variant) {
    TwoTargets arm;
    const wbik::JointLimitCost cost(arm.model);
    wbik::SolverOptions options;
    options.gain = 0.6;
    wbik::Solver solver(arm.model, arm.tasks, &cost, options);
    if (variant == 1) arm.tip.setGain(0.6).setActive(true);  // the same gain, set
    if (variant == 2) {
      arm.middle.setGain(0.1);
      arm.middle.clearGain();
    }
    arm.setTargets(0.05);
    for (int k = 0; k < 200; ++k)
      ASSERT_TRUE(solver.step(arm.data, arm.q, 0.01).ok());
    runs[variant] = arm.q;
  }
  EXPECT_EQ(runs[0], runs[1]);
  EXPECT_EQ(runs[0], runs[2]);
}

TEST(TaskGain, AnInactiveTaskWithAGainLeavesTheOthersRows) {
  TwoTargets arm;
  wbik::Solver solver(arm.model, arm.tasks, nullptr);
  arm.tip.setGain(0.3);
  arm.tip.setActive(false);
  arm.setTargets(1e-6);
  const double before = arm.middleError();
  ASSERT_TRUE(solver.step(arm.data, arm.q, 0.01).ok());
  EXPECT_LT(arm.middleError(), 1e-3 * before);  // the middle task keeps the solver's gain 1
}

TEST(TaskGain, BadGainsAreRefusedNamingTheTask) {
  TwoTargets arm;
  ASSERT_NE(arm.tip.name().find("tip"), std::string::npos);
  arm.tip.setGain(0.4);
  for (double bad : {0.0, -0.5, 1.5, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    try {
      arm.tip.setGain(bad);
      ADD_FAILURE() << "gain " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("task '" + arm.tip.name() + "'"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("(0, 1]"), std::string::npos) << e.what();
    }
    EXPECT_EQ(arm.tip.gain(), 0.4);
  }
}

TEST(TaskGain, StepsWithOwnGainsDoNotAllocate) {
  TwoTargets arm;
  const wbik::JointLimitCost cost(arm.model);
  wbik::Solver solver(arm.model, arm.tasks, &cost);
  arm.setTargets(0.2);
  ASSERT_EQ(wbik_test::missedControlAllocations(), 0);
  wbik_test::AllocationScope scope;
  for (int k = 0; k < 300; ++k) {
    arm.tip.setGain(k % 2 ? 0.3 : 0.9);
    if (k % 5 == 0) arm.middle.clearGain();
    if (k % 5 == 2) arm.middle.setGain(0.5);
    ASSERT_TRUE(solver.step(arm.data, arm.q, 0.01).ok());
  }
  EXPECT_EQ(scope.count(), 0);
}

}  // namespace
