// TALOS (shared/urdf/talos_full_v2.urdf, fixed at its base link) reaching with both hands while
// its head camera turns to a point 88 degrees away: the joint limits inside the solve
// (docs/limits.md). The head pans at 1 rad/s at most; the torso and arms take over the rest, so
// the hands stay on their references while the gaze lags its target, and the status names the
// head joints held at their limits.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "humanoid_reach_gaze_scenario.hpp"
#include "support/test_support.hpp"

namespace {

namespace rg = wbik::reach_gaze;

constexpr double kGazeTurn = 88.0 * rg::kPi / 180.0;

struct GazeRun {
  int steps = 0, failed = 0;
  double max_hand_error = 0.0;       // m, after every step
  double smallest_scale = 1.0;       // task scale over the run
  double smallest_hand_scale = 1.0;  // the hand tasks' own scales over the run
  bool only_gaze_scaled = true;      // every scaled step scaled the gaze (task 2) alone
  double gaze_lag_at_half = 0.0;     // rad, camera axis to the final target at t = 0.5 s
  double final_gaze_angle = 0.0;     // rad, to the final target at the end
  int head_saturated_steps = 0;      // steps with a head joint held at a limit
  bool head_named = false;           // the status line names head_2_joint (velocity)
  double worst_limit_excess = 0.0;   // beyond any position or velocity limit, driven joints
};

// `sweep_rate` > 0: the gaze target moves along the arc to the final one at this rate (rad/s);
// 0: it jumps there at once.
GazeRun run(const wbik::Model& model, double sweep_rate) {
  const rg::Settings settings;
  wbik::TaskSet tasks;
  auto& left = tasks.add<wbik::PositionTask>(model, rg::kLeftHand);
  auto& right = tasks.add<wbik::PositionTask>(model, rg::kRightHand);
  auto& gaze = tasks.add<wbik::LookAtTask>(model, rg::kCamera, Eigen::Vector3d::UnitZ());
  const wbik::JointLimitCost cost(model);
  wbik::Solver solver(model, tasks, &cost);
  std::vector<std::string> held;
  for (const std::string& name : model.dofNames())
    if (name.rfind("leg_", 0) == 0 || name.rfind("gripper_", 0) == 0) held.push_back(name);
  solver.setHeldOut(held);

  const rg::Frames frames(model);
  wbik::Data data(model);
  Eigen::VectorXd q = model.zeroPoints();
  wbik::forwardKinematics(model, data, q);
  const Eigen::Vector3d left0 = data.frame_pose[frames.left].translation();
  const Eigen::Vector3d right0 = data.frame_pose[frames.right].translation();
  const Eigen::Vector3d mirror(1.0, -1.0, 1.0);
  // The final target: the optical axis turned by 88 degrees about the view's "up" (the world z
  // made perpendicular to the axis), 2 m from the camera.
  const Eigen::Vector3d eye = data.frame_pose[frames.camera].translation();
  const Eigen::Vector3d axis0 = data.frame_pose[frames.camera].linear().col(2);
  const Eigen::Vector3d up = (Eigen::Vector3d::UnitZ() - axis0.z() * axis0).normalized();
  auto targetAt = [&](double angle) -> Eigen::Vector3d {
    return eye + 2.0 * (Eigen::AngleAxisd(angle, up) * axis0);
  };
  const Eigen::Vector3d final_target = targetAt(kGazeTurn);
  auto angleToFinal = [&]() {
    const Eigen::Isometry3d& camera = data.frame_pose[frames.camera];
    const Eigen::Vector3d sight = (final_target - camera.translation()).normalized();
    return std::acos(std::clamp(camera.linear().col(2).dot(sight), -1.0, 1.0));
  };

  GazeRun result;
  const int head = model.velocityIndex("head_2_joint");
  const int steps =
      static_cast<int>(std::lround((settings.reach_time + settings.hold_time) / settings.dt));
  char line[512];
  for (int k = 1; k <= steps; ++k) {
    const double t = k * settings.dt;
    const double blend = 0.5 * (1.0 - std::cos(rg::kPi * std::min(1.0, t / settings.reach_time)));
    const Eigen::Vector3d left_ref = left0 + blend * settings.reach;
    const Eigen::Vector3d right_ref = right0 + blend * settings.reach.cwiseProduct(mirror);
    left.setReference(left_ref);
    right.setReference(right_ref);
    gaze.setReference(sweep_rate > 0.0 ? targetAt(std::min(kGazeTurn, sweep_rate * t))
                                       : final_target);
    const Eigen::VectorXd q_before = q;
    const wbik::SolverStatus status = solver.step(data, q, settings.dt);
    if (!status.ok()) {
      ++result.failed;
      continue;
    }
    ++result.steps;
    const wbik::SaturationReport& s = status.saturation;
    result.smallest_scale = std::min(result.smallest_scale, s.task_scale);
    result.smallest_hand_scale =
        std::min({result.smallest_hand_scale, s.task_scales[0], s.task_scales[1]});
    if (s.task_scale < 1.0) result.only_gaze_scaled &= s.first_scaled_task == 2;
    bool head_held = false;
    for (int i = 0; i < s.listed(); ++i) {
      const wbik::SaturatedCoordinate& c = s.coordinates[static_cast<std::size_t>(i)];
      head_held |= model.velocityNames()[static_cast<std::size_t>(c.dof)].rfind("head_", 0) == 0;
      if (c.dof == head && c.limit == wbik::LimitKind::Velocity) {
        wbik::describe(s, &model.velocityNames(), line, sizeof line);
        result.head_named |= std::string(line).find("head_2_joint (velocity") != std::string::npos;
      }
    }
    result.head_saturated_steps += head_held;
    for (int i = 0; i < model.nv(); ++i) {
      const std::size_t u = static_cast<std::size_t>(i);
      if (solver.heldOut(i)) continue;
      const double v = (q[i] - q_before[i]) / settings.dt;
      result.worst_limit_excess =
          std::max({result.worst_limit_excess, std::abs(v) - model.velocityLimits()[i],
                    model.bounded()[u] ? model.lowerLimits()[i] - q[i] : 0.0,
                    model.bounded()[u] ? q[i] - model.upperLimits()[i] : 0.0});
    }
    wbik::forwardKinematics(model, data, q);
    const Eigen::Vector3d l = data.frame_pose[frames.left].translation();
    const Eigen::Vector3d r = data.frame_pose[frames.right].translation();
    result.max_hand_error =
        std::max({result.max_hand_error, (l - left_ref).norm(), (r - right_ref).norm()});
    if (k == static_cast<int>(std::lround(0.5 / settings.dt)))
      result.gaze_lag_at_half = angleToFinal();
    result.final_gaze_angle = angleToFinal();
  }
  return result;
}

wbik::Model talos() {
  return wbik::loadUrdfFile(wbik_test::sharedUrdfDir() + "/talos_full_v2.urdf");
}

TEST(TalosReachGazeLimits, HandsTrackWhileTheGazeLagsAtTheHeadsSpeedLimit) {
  const std::string path = wbik_test::sharedUrdfDir() + "/talos_full_v2.urdf";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent";
  const wbik::Model model = talos();
  ASSERT_EQ(model.velocityLimits()[model.velocityIndex("head_2_joint")], 1.0);
  // The target sweeps to 88 degrees at 1.5 rad/s, more than the head pans: the head is held at
  // its speed limit (and later at its position limit) and the torso turns the camera the rest of
  // the way, the arms keeping the hands where they should be.
  const GazeRun r = run(model, 1.5);
  EXPECT_EQ(r.failed, 0);
  EXPECT_EQ(r.steps, 3000);
  EXPECT_LT(r.max_hand_error, 1e-3);
  EXPECT_EQ(r.smallest_scale, 1.0);  // the others take over the head's share
  EXPECT_GT(r.head_saturated_steps, 100);
  EXPECT_TRUE(r.head_named);
  EXPECT_GT(r.gaze_lag_at_half, 0.5);   // still on its way to the target after 0.5 s
  EXPECT_LT(r.final_gaze_angle, 1e-3);  // and there at the end
  EXPECT_LE(r.worst_limit_excess, 1e-9);
  std::printf(
      "sweep: largest hand error %.3f mm, %d steps with a head joint saturated, gaze "
      "%.3f rad off the target after 0.5 s\n",
      1e3 * r.max_hand_error, r.head_saturated_steps, r.gaze_lag_at_half);
}

TEST(TalosReachGazeLimits, AGazeTargetThatJumpsScalesTheGazeAloneAndNeverFails) {
  // A jump of 88 degrees asks for 1.5 rad / dt at the camera. Tasks are scaled in the reverse of
  // their order (docs/limits.md): the gaze, added last, falls far below 1 while the hands, added
  // first, keep their scale of 1 and track; no step fails, no limit is exceeded and the status
  // names the head joints.
  const std::string path = wbik_test::sharedUrdfDir() + "/talos_full_v2.urdf";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent";
  const GazeRun r = run(talos(), 0.0);
  EXPECT_EQ(r.failed, 0);
  EXPECT_EQ(r.steps, 3000);
  EXPECT_LT(r.smallest_scale, 0.01);
  EXPECT_EQ(r.smallest_hand_scale, 1.0);
  EXPECT_TRUE(r.only_gaze_scaled);
  EXPECT_LT(r.max_hand_error, 1e-3);
  EXPECT_GT(r.gaze_lag_at_half, 0.1);  // the gaze lags: still off its target after 0.5 s
  EXPECT_TRUE(r.head_named);
  EXPECT_LE(r.worst_limit_excess, 1e-9);
  EXPECT_LT(r.final_gaze_angle, 1e-3);
  std::printf(
      "jump: smallest task scale %.2e, largest hand error %.3f mm, gaze %.3f rad off "
      "after 0.5 s\n",
      r.smallest_scale, 1e3 * r.max_hand_error, r.gaze_lag_at_half);
}

}  // namespace
