// The arm_pose_tracking example on the shared Panda URDF: the tracking figures docs/examples.md
// shows, each bound within about 10x of the measured value.

#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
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

TEST(ArmPoseTracking, ARateThatSuitsAsimoNoLongerThrowsTheCommandAcrossTheBox) {
  // 0.5 per second, a rate that suits ASIMO's intervals, on the Panda at 250 Hz. Without a cap
  // the Panda's larger task-space gradient moves the command by millimetres per step; the
  // default cap holds it to the box's width (40 mm) per 0.1 s, 1.6 mm per step.
  if (!std::filesystem::exists(pandaPath())) GTEST_SKIP() << pandaPath() << " is absent";
  // The URDF as loaded, without the ready posture as zero points: the cost pulls toward
  // mid-range, as for a first try on a new robot.
  const wbik::Model model = wbik::ModelBuilder(wbik::parseUrdfFile(pandaPath())).build();
  arm::Settings settings;
  settings.dt = 0.004;
  settings.start_ready = true;
  settings.box_rate = 0.5;
  settings.box_max_speed = std::numeric_limits<double>::infinity();
  const arm::Result uncapped = arm::run(model, true, settings);
  settings.box_max_speed = 0.0;  // the interval's default
  const arm::Result capped = arm::run(model, true, settings);
  const double default_speed = 0.04 / wbik::DisplacementInterval::kDefaultCrossingTime;
  // Uncapped, the command moves at up to 0.768 m/s (3.1 mm per step) and the joint velocity
  // bounds cut in (measured: 7 steps).
  EXPECT_GT(uncapped.max_command_speed, 1.5 * default_speed);
  EXPECT_GT(uncapped.velocity_clamped_steps, 0);
  // Capped: at most the box's width per 0.1 s (measured 0.336 m/s after clipping), no clamped
  // step, the command tracked to 3.8 um.
  EXPECT_LE(capped.max_command_speed, default_speed * (1.0 + 1e-12));
  EXPECT_EQ(capped.velocity_clamped_steps, 0);
  EXPECT_EQ(capped.failed_steps, 0);
  EXPECT_LT(capped.max_position_error, 4e-5);
  EXPECT_LT(capped.max_circle_deviation, settings.box_half_sizes.norm() + 1e-6);
}

TEST(ArmPoseTracking, AFileWithoutThePandasJointsIsAClearError) {
  EXPECT_THROW(arm::loadArm(wbik_test::modelPath("asimo21.urdf")), wbik::ModelError);
}

}  // namespace
