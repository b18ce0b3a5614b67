// A frame argument "" is the world, for every task that takes frame names (docs/tasks.md,
// "Frames and conventions"): as the frame a value is expressed in, and as the frame a task
// measures, where it gives a fixed point, seen from a moving frame or as one end of a difference.
// Tasks that would then be constant refuse it with std::invalid_argument, not "unknown frame ''".

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "support/task_test_helpers.hpp"
#include "support/test_support.hpp"
#include "wbik/errors.hpp"
#include "wbik/tasks/attitude_1d_task.hpp"
#include "wbik/tasks/attitude_2d_task.hpp"
#include "wbik/tasks/orientation_task.hpp"
#include "wbik/tasks/pose_task.hpp"
#include "wbik/tasks/position_task.hpp"
#include "wbik/tasks/relative_position_task.hpp"

namespace {

const Eigen::Vector3d kWorldPoint(0.4, -0.3, 1.1);

Eigen::Isometry3d poseOf(const wbik::Model& model, const wbik::Data& data, const char* frame) {
  return data.frame_pose[std::size_t(model.frameIndex(frame))];
}

TEST(WorldFrameArguments, AWorldPointSeenFromAMovingFrame) {
  const wbik::Model& model = wbik_test::smallTree();
  wbik::PositionTask task(model, "", kWorldPoint, "head");
  EXPECT_EQ(task.name(), "position(world in head)");
  wbik::Data data(model);
  std::mt19937 rng(3);
  for (int s = 0; s < 10; ++s) {
    wbik_test::evaluate(model, data, task, wbik_test::randomConfiguration(model, rng));
    EXPECT_LT((task.value() - poseOf(model, data, "head").inverse() * kWorldPoint).norm(), 1e-14);
  }
  EXPECT_LT(wbik_test::maxJacobianError(
                model, task, [&] { return task.value(); }, 30),
            1e-6);
}

TEST(WorldFrameArguments, AFrameRelativeToAWorldPoint) {
  const wbik::Model& model = wbik_test::smallTree();
  wbik::RelativePositionTask to_point(model, "l_tip", Eigen::Vector3d::Zero(), "", kWorldPoint);
  wbik::RelativePositionTask from_point(model, "", kWorldPoint, "r_tip", Eigen::Vector3d::Zero(),
                                        "torso");
  EXPECT_EQ(to_point.name(), "relative_position(l_tip - world)");
  wbik::Data data(model);
  std::mt19937 rng(5);
  for (int s = 0; s < 10; ++s) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    wbik_test::evaluate(model, data, to_point, q);
    wbik_test::evaluate(model, data, from_point, q);
    EXPECT_LT(
        (to_point.value() - (poseOf(model, data, "l_tip").translation() - kWorldPoint)).norm(),
        1e-14);
    const Eigen::Isometry3d torso = poseOf(model, data, "torso");
    EXPECT_LT((from_point.value() - torso.linear().transpose() *
                                        (kWorldPoint - poseOf(model, data, "r_tip").translation()))
                  .norm(),
              1e-14);
  }
  for (wbik::RelativePositionTask* task : {&to_point, &from_point})
    EXPECT_LT(wbik_test::maxJacobianError(
                  model, *task, [&] { return task->value(); }, 30),
              1e-6)
        << task->name();
}

TEST(WorldFrameArguments, TheWorldOrientationSeenFromAFrame) {
  const wbik::Model& model = wbik_test::smallTree();
  wbik::OrientationTask task(model, "", "l_tip");
  wbik::Data data(model);
  std::mt19937 rng(7);
  const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
  const Eigen::MatrixXd J = wbik_test::evaluate(model, data, task, q);
  EXPECT_LT((task.value() - poseOf(model, data, "l_tip").linear().transpose()).norm(), 1e-14);
  // The relative angular velocity of the world in l_tip is minus l_tip's own, in its axes.
  wbik::OrientationTask tip(model, "l_tip");
  const Eigen::MatrixXd J_tip = wbik_test::evaluate(model, data, tip, q);
  EXPECT_LT((J + poseOf(model, data, "l_tip").linear().transpose() * J_tip).norm(), 1e-14);
}

TEST(WorldFrameArguments, ConstantTasksAreRefusedWithAReason) {
  const wbik::Model& model = wbik_test::smallTree();
  EXPECT_THROW(wbik::PositionTask(model, ""), std::invalid_argument);
  EXPECT_THROW(wbik::PositionTask(model, "", kWorldPoint, ""), std::invalid_argument);
  EXPECT_THROW(wbik::RelativePositionTask(model, "", ""), std::invalid_argument);
  EXPECT_THROW(wbik::OrientationTask(model, ""), std::invalid_argument);
  EXPECT_THROW(wbik::PoseTask(model, ""), std::invalid_argument);
  EXPECT_THROW(wbik::Attitude2DTask(model, ""), std::invalid_argument);
  EXPECT_THROW(wbik::Attitude1DTask(model, "", Eigen::Vector3d::UnitZ(), wbik::FrameAxis{}),
               std::invalid_argument);
  // An unknown name is still a ModelError.
  EXPECT_THROW(wbik::PositionTask(model, "l_tipp"), wbik::ModelError);
}

}  // namespace
