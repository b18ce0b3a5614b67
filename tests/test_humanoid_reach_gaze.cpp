// The humanoid_reach_gaze example on the shared TALOS URDF: the figures docs/examples.md shows,
// each bound within about 10x of the measured value.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "humanoid_reach_gaze_scenario.hpp"
#include "support/test_support.hpp"

namespace {

namespace rg = wbik::reach_gaze;

TEST(HumanoidReachGaze, HandsReachWhileTheCameraKeepsThemInView) {
  const std::string path = wbik_test::sharedUrdfDir() + "/talos_full_v2.urdf";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent";
  const wbik::Model model = wbik::loadUrdfFile(path);
  const rg::Result r = rg::run(model);
  EXPECT_EQ(r.failed_steps, 0);
  EXPECT_EQ(r.steps, 3000);
  EXPECT_NEAR(r.hands_moved, rg::Settings().reach.norm(), 1e-3);  // the whole reach, 0.227 m
  // The head turns at its 1 rad/s velocity limit for about the first 0.3 s; the torso and the
  // arms take over its share (docs/limits.md), so the hands hardly lag.
  EXPECT_LT(r.max_hand_error, 2e-3);     // measured 2.0e-4 m
  EXPECT_LT(r.final_hand_error, 2e-10);  // measured 1.8e-11 m
  EXPECT_GT(r.start_gaze_angle, 0.3);    // measured 0.317 rad: the camera starts looking elsewhere
  EXPECT_LT(r.max_gaze_angle_late, 6e-7);  // measured 5.6e-8 rad: the hands centred after 0.5 s
  EXPECT_GT(r.min_limit_margin, 0.1);      // measured 0.167 rad
  EXPECT_EQ(r.max_held_motion, 0.0);       // legs and grippers held out stay where they were
}

}  // namespace
