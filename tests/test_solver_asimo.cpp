// The solver on the paper's model: reachable targets are reached from random starts, in position
// and attitude, while the held-out coordinates stay exactly where the caller put them; and the
// forward kinematics of only the frames the tasks read changes no step.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <random>

#include "support/command_tasks.hpp"
#include "support/test_support.hpp"
#include "wbik/intervals/box_interval.hpp"
#include "wbik/intervals/cone_interval.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/random_configuration.hpp"
#include "wbik/solver.hpp"
#include "wbik/tasks/attitude_1d_task.hpp"
#include "wbik/tasks/attitude_2d_task.hpp"
#include "wbik/tasks/orientation_task.hpp"
#include "wbik/tasks/position_task.hpp"
#include "wbik/tasks/relative_position_task.hpp"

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

// The pouring tasks with both intervals, stepped in closed loop once with the kinematic subset
// the tasks declare and once with full forward kinematics: the same q, bit for bit, every step.
TEST(SolverOnAsimo, KinematicSubsetGivesTheSameStepsAsFullForwardKinematics) {
  const wbik::Model& model = wbik_test::asimo();
  struct Pouring {
    wbik::TaskSet tasks;
    wbik::JointLimitCost cost;
    wbik::RelativePositionTask& relative;
    wbik::Attitude1DTask& inclination;
    wbik::Attitude2DTask& glass;
    std::unique_ptr<wbik::Solver> solver;
    wbik::Data data;
    Pouring(const wbik::Model& m, bool full)
        : cost(m),
          relative(tasks.add<wbik::RelativePositionTask>(m, "bottle_tip", "glass_orifice")),
          inclination(tasks.add<wbik::Attitude1DTask>(m, "bottle_tip", Eigen::Vector3d::UnitZ())),
          glass(tasks.add<wbik::Attitude2DTask>(m, "glass_orifice", Eigen::Vector3d::UnitZ())),
          data(m) {
      // Inactive, so it adds no rows; its default framesRead still forces full kinematics.
      if (full) tasks.add<wbik_test::AnyFrameTask>().setActive(false);
      tasks
          .attachInterval<wbik::BoxInterval>(relative, Eigen::Vector3d(0.02, 0.02, 0.04), 0.02,
                                             0.002)
          .setSlowDownBand(0.25);
      tasks.attachInterval<wbik::ConeInterval>(glass, 0.26, 0.4, 0.002).setSlowDownBand(0.25);
      relative.setReference(Eigen::Vector3d(0.0, 0.0, 0.2));
      glass.setReferenceAxis(Eigen::Vector3d::UnitZ());
      solver = std::make_unique<wbik::Solver>(m, tasks, &cost);
      solver->setHeldOut({"heel_x", "heel_y", "heel_rz", "ub_x", "ub_y"});
    }
  };
  Pouring subset(model, false), full(model, true);
  const auto& joints = subset.solver->kinematicSubset().joints();
  EXPECT_LT(joints.size(), static_cast<std::size_t>(model.numJoints()));
  EXPECT_EQ(std::count(joints.begin(), joints.end(), model.jointIndex("head_pan")), 0);
  EXPECT_EQ(full.solver->kinematicSubset().joints().size(),
            static_cast<std::size_t>(model.numJoints()));

  std::mt19937 rng(77);
  Eigen::VectorXd q_subset = wbik::randomConfiguration(model, rng, 0.2);
  Eigen::VectorXd q_full = q_subset;
  int intervals_moved = 0;
  for (int k = 0; k < 1500; ++k) {
    const double phi = std::min(3.0, 0.004 * k);  // through the upright pole and most of a pour
    subset.inclination.setReference(Eigen::VectorXd::Constant(1, phi));
    full.inclination.setReference(Eigen::VectorXd::Constant(1, phi));
    const wbik::SolverStatus a = subset.solver->step(subset.data, q_subset, 0.002);
    const wbik::SolverStatus b = full.solver->step(full.data, q_full, 0.002);
    ASSERT_TRUE(a.ok()) << k;
    ASSERT_TRUE(b.ok()) << k;
    ASSERT_EQ(a.damping, b.damping) << k;
    for (int i = 0; i < model.nq(); ++i)
      ASSERT_EQ(q_subset[i], q_full[i]) << "step " << k << ", coordinate " << i;
    intervals_moved += subset.glass.commandAxis() != subset.glass.referenceAxis();
  }
  EXPECT_GT(intervals_moved, 0);  // the cone, and with it eq. 9, took part
}

/// The pouring tasks without intervals, each added as it is or behind an AnyColumnsTask.
struct WrappablePouring {
  wbik::TaskSet tasks;
  wbik::JointLimitCost cost;
  wbik::RelativePositionTask* relative;
  wbik::Attitude1DTask* inclination;
  std::unique_ptr<wbik::Solver> solver;
  wbik::Data data;
  template <class T, class... Args>
  T& add(bool wrapped, Args&&... args) {
    if (!wrapped) return tasks.add<T>(std::forward<Args>(args)...);
    auto& wrapper =
        tasks.add<wbik_test::AnyColumnsTask>(std::make_unique<T>(std::forward<Args>(args)...));
    return static_cast<T&>(wrapper.inner());
  }
  WrappablePouring(const wbik::Model& m, bool wrapped) : cost(m), data(m) {
    relative = &add<wbik::RelativePositionTask>(wrapped, m, "bottle_tip", "glass_orifice");
    inclination = &add<wbik::Attitude1DTask>(wrapped, m, "bottle_tip", Eigen::Vector3d::UnitZ());
    add<wbik::Attitude2DTask>(wrapped, m, "glass_orifice", Eigen::Vector3d::UnitZ());
    relative->setReference(Eigen::Vector3d(0.0, 0.0, 0.2));
    wbik::SolverOptions options;
    options.clamp_velocity = false;  // q-dot as eq. 2 gives it
    solver = std::make_unique<wbik::Solver>(m, tasks, &cost, options);
    solver->setHeldOut({"heel_x", "heel_y", "heel_rz", "ub_x", "ub_y"});
  }
};

// The pouring tasks declare their columns (Task::columnsWritten): the solver packs the 14 the
// arms and the trunk move and gives the head, which no task moves, the null-space term alone.
// Against the same tasks behind a wrapper that declares nothing, so that every active column
// is packed: the same steps up to rounding.
TEST(SolverOnAsimo, ColumnsNoTaskWritesMoveByTheNullSpaceTermAlone) {
  const wbik::Model& model = wbik_test::asimo();
  WrappablePouring declared(model, false), wrapped(model, true);
  std::vector<int> columns;
  ASSERT_TRUE(declared.tasks.columnsWritten(model, columns));
  EXPECT_FALSE(wrapped.tasks.columnsWritten(model, columns));
  const int head_pan = model.dofIndex("head_pan"), head_tilt = model.dofIndex("head_tilt");

  std::mt19937 rng(78);
  Eigen::VectorXd q_declared = wbik::randomConfiguration(model, rng, 0.2);
  Eigen::VectorXd q_wrapped = q_declared;
  Eigen::VectorXd gradient(model.nv());
  const double alpha = declared.solver->options().null_space_step;
  for (int k = 0; k < 600; ++k) {
    const double phi = std::min(3.0, 0.006 * k);
    declared.inclination->setReference(Eigen::VectorXd::Constant(1, phi));
    wrapped.inclination->setReference(Eigen::VectorXd::Constant(1, phi));
    declared.cost.gradient(model, declared.data, q_declared, gradient);
    const wbik::SolverStatus a = declared.solver->step(declared.data, q_declared, 0.002);
    const wbik::SolverStatus b = wrapped.solver->step(wrapped.data, q_wrapped, 0.002);
    ASSERT_TRUE(a.ok() && b.ok()) << k;
    const Eigen::VectorXd& qdot = declared.solver->jointVelocity();
    for (int c : {head_pan, head_tilt}) {
      const double w = declared.solver->inverseWeights()[c];
      EXPECT_EQ(qdot[c], w * -(alpha * gradient[c])) << "step " << k;
    }
    const Eigen::VectorXd& qdot_all = wrapped.solver->jointVelocity();
    ASSERT_LE((qdot - qdot_all).cwiseAbs().maxCoeff(),
              1e-12 * (1.0 + qdot_all.cwiseAbs().maxCoeff()))
        << "step " << k;
    q_wrapped = q_declared;  // compare single steps, not diverging trajectories
  }
}

}  // namespace
