// A floating TALOS (shared/urdf/talos_full_v2.urdf on a floating root joint) whose pelvis pitches
// from upright to 120 degrees and back while both hands hold their poses relative to the pelvis.
// With a base on SE(3) there is no singularity on the way: the pelvis orientation is tracked
// within 0.01 degrees throughout and the solver never damps, also at 90 degrees, where an Euler-
// angle base would lose a rotation direction.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "support/test_support.hpp"
#include "wbik/wbik.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;

TEST(TalosFloatingPitch, PelvisSweepsToOneHundredTwentyDegreesWithoutDamping) {
  const std::string path = wbik_test::sharedUrdfDir() + "/talos_full_v2.urdf";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent";
  wbik::UrdfOptions options;
  options.root_joint = wbik::RootJoint::Floating;
  const wbik::Model model = wbik::loadUrdfFile(path, options);
  ASSERT_EQ(model.nq(), model.nv() + 1);

  const char* pelvis = "base_link";
  wbik::TaskSet tasks;
  auto& orientation = tasks.add<wbik::OrientationTask>(model, pelvis);
  auto& position = tasks.add<wbik::PositionTask>(model, pelvis);
  auto& left =
      tasks.add<wbik::PoseTask>(model, "gripper_left_base_link", Eigen::Vector3d::Zero(), pelvis);
  auto& right =
      tasks.add<wbik::PoseTask>(model, "gripper_right_base_link", Eigen::Vector3d::Zero(), pelvis);
  const wbik::JointLimitCost cost(model);
  wbik::Solver solver(model, tasks, &cost);
  std::vector<std::string> held;
  for (const std::string& name : model.velocityNames())
    if (name.rfind("leg_", 0) == 0 || name.rfind("gripper_", 0) == 0) held.push_back(name);
  solver.setHeldOut(held);

  wbik::Data data(model);
  Eigen::VectorXd q = model.zeroPoints();
  q[model.dofIndex("root_joint_z")] = 1.0;
  wbik::forwardKinematics(model, data, q);
  const auto pose = [&](const char* frame) {
    return data.frame_pose[static_cast<std::size_t>(model.frameIndex(frame))];
  };
  const Eigen::Isometry3d pelvis0 = pose(pelvis);
  const Eigen::Isometry3d left0 = pelvis0.inverse() * pose("gripper_left_base_link");
  const Eigen::Isometry3d right0 = pelvis0.inverse() * pose("gripper_right_base_link");
  position.setReference(pelvis0.translation());
  left.setReference(left0);
  right.setReference(right0);

  // 0 -> 120 degrees -> 0 about the pelvis' y axis, a cosine ramp each way (2 s per way).
  const double dt = 1e-3, duration = 2.0, peak = 120.0 * kDegree;
  const int steps = static_cast<int>(std::lround(2.0 * duration / dt));
  double worst_orientation = 0.0, worst_hand = 0.0, largest_pitch = 0.0;
  double smallest_singular_value_near_90 = std::numeric_limits<double>::infinity();
  int damped_steps = 0, failed = 0, near_90 = 0;
  for (int k = 1; k <= steps; ++k) {
    const double t = k * dt;
    const double phase = t <= duration ? t / duration : (2.0 * duration - t) / duration;
    const double pitch = peak * 0.5 * (1.0 - std::cos(kPi * phase));
    const Eigen::Matrix3d target =
        pelvis0.linear() * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
    orientation.setReference(target);
    const wbik::SolverStatus status = solver.step(data, q, dt);
    if (!status.ok()) {
      ++failed;
      continue;
    }
    damped_steps += status.damped;
    wbik::forwardKinematics(model, data, q);
    const Eigen::AngleAxisd miss(target.transpose() * pose(pelvis).linear());
    worst_orientation = std::max(worst_orientation, miss.angle());
    const Eigen::Isometry3d relative = pose(pelvis).inverse() * pose("gripper_left_base_link");
    worst_hand = std::max(worst_hand, (relative.translation() - left0.translation()).norm());
    const Eigen::AngleAxisd pelvis_turn(pelvis0.linear().transpose() * pose(pelvis).linear());
    largest_pitch = std::max(largest_pitch, pelvis_turn.angle());
    if (std::abs(pitch - 90.0 * kDegree) < 1.0 * kDegree) {
      ++near_90;
      smallest_singular_value_near_90 =
          std::min(smallest_singular_value_near_90, status.min_singular_value);
    }
  }
  EXPECT_EQ(failed, 0);
  EXPECT_LT(worst_orientation, 0.01 * kDegree) << worst_orientation / kDegree << " deg";
  EXPECT_LT(worst_hand, 1e-4) << "m, left hand relative to the pelvis";
  EXPECT_NEAR(largest_pitch, peak, 0.01 * kDegree) << "the sweep reaches 120 degrees";
  EXPECT_GT(near_90, 10) << "steps within 1 degree of 90";
  EXPECT_EQ(damped_steps, 0);
  EXPECT_GT(smallest_singular_value_near_90, solver.options().singular_threshold);
  // Back upright, and the quaternion still unit.
  EXPECT_LT(Eigen::AngleAxisd(pelvis0.linear().transpose() * pose(pelvis).linear()).angle(),
            0.01 * kDegree);
  EXPECT_NEAR(q.segment<4>(model.dofIndex("root_joint_qx")).norm(), 1.0, 1e-15);
}

}  // namespace
