// The solver on the paper's model: reachable targets are reached from random starts, in position
// and attitude, while the held-out coordinates stay exactly where the caller put them.
#include <gtest/gtest.h>

#include <random>

#include "support/test_support.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/solver.hpp"
#include "wbik/tasks/attitude_2d_task.hpp"
#include "wbik/tasks/orientation_task.hpp"
#include "wbik/tasks/position_task.hpp"

namespace {

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

const Eigen::Isometry3d& pose(const wbik::Model& model, const wbik::Data& data, const char* f) {
  return data.frame_pose[static_cast<std::size_t>(model.frameIndex(f))];
}

TEST(SolverOnAsimo, ReachesPositionAndAttitudeTargetsFromRandomStarts) {
  const wbik::Model& model = wbik_test::asimo();
  wbik::TaskSet tasks;
  auto& left = tasks.add<wbik::PositionTask>(model, "l_hand_ref");     // 3 rows
  auto& right = tasks.add<wbik::OrientationTask>(model, "r_hand");     // 3 rows
  auto& gaze = tasks.add<wbik::Attitude2DTask>(model, "head_camera");  // 2 rows
  const wbik::JointLimitCost cost(model);
  wbik::SolverOptions options;
  options.null_space_step = 0.5;
  wbik::Solver solver(model, tasks, &cost, options);
  const std::vector<std::string> held = {"heel_x", "heel_y", "heel_rz", "ub_x", "ub_y"};
  solver.setHeldOut(held);
  wbik::Data data(model);
  std::mt19937 rng(2024);
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    // Targets from a random configuration; the start is another one part of the way off.
    const Eigen::VectorXd goal = wbik_test::randomConfiguration(model, rng, 0.15);
    Eigen::VectorXd q = goal + 0.3 * (wbik_test::randomConfiguration(model, rng, 0.15) - goal);
    for (const std::string& name : held)
      q[model.dofIndex(name)] = goal[model.dofIndex(name)];
    wbik::forwardKinematics(model, data, goal);
    left.setReference(pose(model, data, "l_hand_ref").translation());
    right.setReference(Eigen::Matrix3d(pose(model, data, "r_hand").linear()));
    const Eigen::Vector3d gaze_axis = pose(model, data, "head_camera").linear().col(2);
    gaze.setReferenceAxis(gaze_axis);
    const Eigen::VectorXd start = q;
    wbik::SolverStatus status;
    for (int k = 0; k < 3000; ++k) {
      status = solver.step(data, q, 0.005);
      ASSERT_TRUE(status.ok());
    }
    EXPECT_FALSE(status.damped);
    wbik::forwardKinematics(model, data, q);
    EXPECT_LT((pose(model, data, "l_hand_ref").translation() - left.reference()).norm(), 1e-6);
    const Eigen::AngleAxisd right_error(pose(model, data, "r_hand").linear().transpose() *
                                        right.reference());
    EXPECT_LT(std::abs(right_error.angle()), 1e-6);
    EXPECT_LT(angleBetween(pose(model, data, "head_camera").linear().col(2), gaze_axis), 1e-6);
    for (const std::string& name : held)
      EXPECT_EQ(q[model.dofIndex(name)], start[model.dofIndex(name)]) << name;
  }
}

}  // namespace
