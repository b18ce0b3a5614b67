// The arm_pose_tracking example on the shared Panda URDF: the tracking figures docs/examples.md
// shows, each bound within about 10x of the measured value.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "arm_pose_tracking_scenario.hpp"
#include "support/test_support.hpp"

namespace {

namespace arm = wbik::arm_tracking;

std::string pandaPath() {
  return wbik_test::sharedUrdfDir() + "/panda.urdf";
}

TEST(ArmPoseTracking, ExactPoseFollowsTheCircleWithTheGripperDown) {
  if (!std::filesystem::exists(pandaPath())) GTEST_SKIP() << pandaPath() << " is absent";
  const wbik::Model model = arm::loadArm(pandaPath());
  const arm::Result r = arm::run(model, false);
  EXPECT_EQ(r.failed_steps, 0);
  EXPECT_EQ(r.steps, 8000);
  EXPECT_LT(r.max_position_error, 4e-7);    // measured 3.8e-8 m
  EXPECT_LT(r.max_circle_deviation, 4e-7);  // the same: no interval
  EXPECT_LT(r.max_rotation_error, 7e-7);    // measured 7.3e-8 rad
  EXPECT_LT(r.max_axis_tilt, 7e-7);         // measured 7.0e-8 rad
  EXPECT_LT(std::abs(r.final_free_rotation), 7e-7);
  EXPECT_GT(r.min_limit_margin, 0.5);  // measured 0.716 rad
}

TEST(ArmPoseTracking, FreeAxisAndBoxHandTheirFreedomToTheJointLimitCost) {
  if (!std::filesystem::exists(pandaPath())) GTEST_SKIP() << pandaPath() << " is absent";
  const wbik::Model model = arm::loadArm(pandaPath());
  const arm::Result exact = arm::run(model, false);
  const arm::Result free = arm::run(model, true);
  EXPECT_EQ(free.failed_steps, 0);
  EXPECT_LT(free.max_position_error, 4e-7);  // to the displaced command; measured 4.1e-8 m
  EXPECT_LT(free.max_rotation_error, 5e-7);  // rows x and y; measured 4.4e-8 rad
  EXPECT_LT(free.max_axis_tilt, 5e-7);       // still straight down; measured 4.9e-8 rad
  // The box (+-20 mm in x and y, 0 in z) is used, and never left: measured 20.46 mm.
  const arm::Settings settings;
  EXPECT_GT(free.max_circle_deviation, 0.015);
  EXPECT_LT(free.max_circle_deviation, settings.box_half_sizes.norm() + 1e-6);
  // The gripper turned about its axis (measured 0.71 deg), and the cost fell (0.0238 -> 0.0180).
  EXPECT_GT(std::abs(free.final_free_rotation), 0.3 * arm::kPi / 180.0);
  EXPECT_LT(free.mean_cost, 0.85 * exact.mean_cost);
}

TEST(ArmPoseTracking, AFileWithoutThePandasJointsIsAClearError) {
  EXPECT_THROW(arm::loadArm(wbik_test::modelPath("asimo21.urdf")), wbik::ModelError);
}

}  // namespace
