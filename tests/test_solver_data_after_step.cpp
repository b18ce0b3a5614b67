// SolverOptions::update_data_after_step: after a step, the poses of the solver's kinematic subset
// in `data` are those of a fresh forward kinematics at the returned q (bit for bit), without it
// those of the q the step started from; the option changes neither the motion nor allocates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "pouring_scenario.hpp"
#include "support/allocation_counter.hpp"
#include "support/task_test_helpers.hpp"
#include "support/test_support.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/solver.hpp"
#include "wbik/tasks/pose_task.hpp"
#include "wbik/tasks/position_task.hpp"

namespace {

/// Largest difference over the subset's frames and joints between `data` and `fresh`.
double subsetGap(const wbik::KinematicSubset& subset, const wbik::Data& data,
                 const wbik::Data& fresh) {
  double gap = 0.0;
  for (int f : subset.frames()) {
    const auto u = static_cast<std::size_t>(f);
    gap = std::max(
        gap, (data.frame_pose[u].matrix() - fresh.frame_pose[u].matrix()).cwiseAbs().maxCoeff());
  }
  for (int j : subset.joints()) {
    const auto u = static_cast<std::size_t>(j);
    gap = std::max(
        gap, (data.joint_pose[u].matrix() - fresh.joint_pose[u].matrix()).cwiseAbs().maxCoeff());
    gap = std::max(gap, (data.joint_axis[u] - fresh.joint_axis[u]).cwiseAbs().maxCoeff());
  }
  return gap;
}

void setUpdate(wbik::Solver& solver, bool update) {
  wbik::SolverOptions options = solver.options();
  options.update_data_after_step = update;
  solver.setOptions(options);
}

TEST(SolverDataAfterStep, PouringPosesAreTheReturnedConfigurationsOnlyWithTheOption) {
  // The pouring scenario's solver (case 4, with both intervals), stepped with a data and q of
  // this test's own (Scenario::step runs a full forward pass for its log), tilting the bottle to
  // 90 degrees from the standing posture.
  const wbik::Model model = wbik::pouring::makeModel(wbik_test::modelPath("asimo21.urdf"));
  wbik::pouring::Settings settings;
  std::vector<Eigen::VectorXd> runs;
  for (bool update : {false, true}) {
    wbik::pouring::Scenario scenario(model, wbik::pouring::paperCases()[3], settings);
    wbik::Solver& solver = scenario.solver();
    setUpdate(solver, update);
    scenario.inclination().setReference(0.5 * wbik::pouring::kPi);
    wbik::Data data(model), fresh(model);
    Eigen::VectorXd q = scenario.q();
    const wbik::KinematicSubset& subset = solver.kinematicSubset();
    ASSERT_FALSE(subset.frames().empty());
    int stale_steps = 0;
    double largest_gap = 0.0;
    const int steps = 1000;
    for (int k = 0; k < steps; ++k) {
      ASSERT_TRUE(solver.step(data, q, settings.dt).ok());
      ASSERT_TRUE(wbik::forwardKinematics(model, fresh, q));
      const double gap = subsetGap(subset, data, fresh);
      stale_steps += gap > 1e-9;
      largest_gap = std::max(largest_gap, gap);
    }
    if (update) {
      EXPECT_EQ(largest_gap, 0.0);
    } else {
      std::printf("without the option: %d of %d steps leave poses off by > 1e-9, up to %.3g\n",
                  stale_steps, steps, largest_gap);
      EXPECT_GT(stale_steps, steps / 2) << "the robot moves: the start's poses differ";
      EXPECT_GT(largest_gap, 1e-4);
    }
    runs.push_back(q);
  }
  EXPECT_EQ(runs[0], runs[1]) << "the option must not change the motion";
}

TEST(SolverDataAfterStep, FloatingBaseTreeMatchesAFreshForwardPass) {
  const wbik::Model& model = wbik_test::smallTree();
  ASSERT_FALSE(model.floatingJoints().empty());
  std::vector<Eigen::VectorXd> runs;
  for (bool update : {false, true}) {
    wbik::TaskSet tasks;
    auto& left = tasks.add<wbik::PoseTask>(model, "l_tip");
    auto& right = tasks.add<wbik::PositionTask>(model, "r_tip");
    const wbik::JointLimitCost cost(model);
    wbik::Solver solver(model, tasks, &cost);
    setUpdate(solver, update);
    wbik::Data data(model), fresh(model);
    Eigen::VectorXd q = wbik::neutralConfiguration(model);
    ASSERT_TRUE(wbik::forwardKinematics(model, fresh, q));
    const auto l_tip = static_cast<std::size_t>(model.frameIndex("l_tip"));
    const auto r_tip = static_cast<std::size_t>(model.frameIndex("r_tip"));
    Eigen::Isometry3d target = fresh.frame_pose[l_tip];
    target.translation() += Eigen::Vector3d(0.1, -0.05, 0.08);
    left.setReference(target);
    right.setReference(fresh.frame_pose[r_tip].translation() + Eigen::Vector3d(0.05, 0.1, 0.0));
    for (int k = 0; k < 200; ++k) {
      ASSERT_TRUE(solver.step(data, q, 0.01).ok());
      ASSERT_TRUE(wbik::forwardKinematics(model, fresh, q));
      const double gap = subsetGap(solver.kinematicSubset(), data, fresh);
      if (update) {
        ASSERT_EQ(gap, 0.0) << "step " << k;
      } else if (k < 5) {
        ASSERT_GT(gap, 1e-6) << "step " << k;
      }
    }
    runs.push_back(q);
  }
  EXPECT_EQ(runs[0], runs[1]);
}

TEST(SolverDataAfterStep, TheSecondForwardPassDoesNotAllocate) {
  const wbik::Model model = wbik::pouring::makeModel(wbik_test::modelPath("asimo21.urdf"));
  wbik::pouring::Settings settings;
  wbik::pouring::Scenario scenario(model, wbik::pouring::paperCases()[3], settings);
  setUpdate(scenario.solver(), true);
  wbik::Data data(model);
  Eigen::VectorXd q = scenario.q();
  scenario.inclination().setReference(0.5 * wbik::pouring::kPi);
  ASSERT_EQ(wbik_test::missedControlAllocations(), 0);
  wbik_test::AllocationScope scope;
  for (int k = 0; k < 1000; ++k)
    ASSERT_TRUE(scenario.solver().step(data, q, settings.dt).ok());
  EXPECT_EQ(scope.count(), 0);
}

}  // namespace
