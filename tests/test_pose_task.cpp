#include "wbik/tasks/pose_task.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "support/allocation_counter.hpp"
#include "support/task_test_helpers.hpp"
#include "support/test_support.hpp"
#include "wbik/errors.hpp"
#include "wbik/intervals/box_interval.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/solver.hpp"
#include "wbik/task_set.hpp"
#include "wbik/urdf.hpp"

namespace {

using wbik::Axes;
using wbik::Axis;
using wbik::PoseTask;

struct Variant {
  std::string frame, expressed_in;
  Eigen::Vector3d point;
  Axes position_axes, rotation_axes;
};

std::vector<Variant> smallTreeVariants() {
  const Eigen::Vector3d p(0.03, -0.02, 0.05);
  return {{"l_tip", "", p, Axes(), Axes()},
          {"l_tip", "ground", p, Axes(), Axes{Axis::X, Axis::Y}},
          {"l_tip", "torso", Eigen::Vector3d::Zero(), Axes{Axis::Z}, Axes()},
          {"r_tool", "l_lower", p, Axes::horizontal(), Axes{Axis::Z}},
          {"l_tip", "r_tip", p, Axes(), Axes{Axis::Y, Axis::Z}},
          {"", "head", p, Axes(), Axes()},  // a world pose seen from the head
          {"pelvis", "", p, Axes{Axis::X, Axis::Z}, Axes{Axis::X}}};
}

const wbik::Model* panda() {
  static const std::string path = wbik_test::sharedUrdfDir() + "/panda.urdf";
  if (!std::filesystem::exists(path)) return nullptr;
  static const wbik::Model model = wbik::loadUrdfFile(path);
  return &model;
}

Eigen::Vector3d rotationVector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd a(R);
  return a.angle() * a.axis();
}

Eigen::Matrix3d exponential(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

// The task's rows against central differences: the position rows of the selected components of
// position(), the rotation rows of the selected components of log(R(q0)^T R(q)), the body angular
// velocity of f relative to r.
double maxJacobianError(const wbik::Model& model, PoseTask& task, unsigned seed) {
  std::mt19937 rng(seed);
  wbik::Data data(model);
  const auto p_rows = task.positionAxes().indices();
  const auto r_rows = task.rotationAxes().indices();
  double worst = 0.0;
  for (int s = 0; s < 50; ++s) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    const Eigen::MatrixXd J = wbik_test::evaluate(model, data, task, q);
    const Eigen::Matrix3d R0 = task.rotation();
    const Eigen::MatrixXd fd = wbik_test::manifoldFiniteDifferenceJacobian(
        model,
        [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
          wbik_test::evaluate(model, data, task, x);
          Eigen::VectorXd v(task.dim());
          const Eigen::Vector3d w = rotationVector(R0.transpose() * task.rotation());
          for (int k = 0; k < task.positionRows(); ++k)
            v[k] = task.position()[p_rows[std::size_t(k)]];
          for (int k = 0; k < task.rotationAxes().count(); ++k)
            v[task.positionRows() + k] = w[r_rows[std::size_t(k)]];
          return v;
        },
        q);
    worst = std::max(worst, (J - fd).cwiseAbs().maxCoeff());
  }
  return worst;
}

TEST(PoseTask, JacobianMatchesFiniteDifferencesOnSmallTree) {
  const wbik::Model& model = wbik_test::smallTree();
  for (const Variant& v : smallTreeVariants()) {
    PoseTask task(model, v.frame, v.point, v.expressed_in, v.position_axes, v.rotation_axes);
    EXPECT_LT(maxJacobianError(model, task, 3), 1e-6) << task.name();
  }
}

TEST(PoseTask, JacobianMatchesFiniteDifferencesOnAsimo) {
  if (!wbik_test::haveAsimo()) GTEST_SKIP() << "models/asimo21.urdf not present";
  const wbik::Model& model = wbik_test::asimo();
  const Eigen::Vector3d p(0.0, 0.02, 0.1);
  PoseTask hand(model, "l_hand", p);
  PoseTask in_body(model, "r_hand", p, "upper_body", Axes(), Axes{Axis::X, Axis::Y});
  PoseTask bottle(model, "bottle_tip", Eigen::Vector3d::Zero(), "glass_orifice");
  for (PoseTask* task : {&hand, &in_body, &bottle})
    EXPECT_LT(maxJacobianError(model, *task, 5), 1e-6) << task->name();
}

TEST(PoseTask, JacobianMatchesFiniteDifferencesOnPanda) {
  const wbik::Model* model = panda();
  if (!model) GTEST_SKIP() << "shared/urdf/panda.urdf not present";
  PoseTask tcp(*model, "panda_hand_tcp");
  PoseTask free_axis(*model, "panda_hand_tcp", Eigen::Vector3d::Zero(), "", Axes(),
                     Axes{Axis::X, Axis::Y});
  PoseTask finger(*model, "panda_leftfinger", Eigen::Vector3d(0, 0, 0.04), "panda_link0");
  for (PoseTask* task : {&tcp, &free_axis, &finger})
    EXPECT_LT(maxJacobianError(*model, *task, 9), 1e-6) << task->name();
}

TEST(PoseTask, ValueAndErrorAgreeWithTheFramePoses) {
  const wbik::Model& model = wbik_test::smallTree();
  wbik::Data data(model);
  std::mt19937 rng(11);
  const Eigen::Vector3d point(0.03, -0.02, 0.05);
  PoseTask task(model, "l_tip", point, "torso", Axes{Axis::X, Axis::Z}, Axes{Axis::Y, Axis::Z});
  ASSERT_EQ(task.dim(), 4);
  ASSERT_EQ(task.commandSize(), 2);
  const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
  wbik_test::evaluate(model, data, task, q);
  const Eigen::Isometry3d& T_tip = data.frame_pose[std::size_t(model.frameIndex("l_tip"))];
  const Eigen::Isometry3d& T_torso = data.frame_pose[std::size_t(model.frameIndex("torso"))];
  const Eigen::Vector3d p = T_torso.inverse() * (T_tip * point);
  const Eigen::Matrix3d R = T_torso.linear().transpose() * T_tip.linear();
  EXPECT_LT((task.position() - p).norm(), 1e-14);
  EXPECT_LT((task.rotation() - R).norm(), 1e-14);
  EXPECT_EQ(task.value()[0], task.position().x());
  EXPECT_EQ(task.value()[1], task.position().z());

  // A reference pose: the position part is the pose applied to the point, the error the body
  // rotation vector with R exp([e]x) = R_cmd on the selected axes.
  const Eigen::Vector3d w(0.3, -0.2, 0.5);
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.linear() = R * exponential(w);
  target.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  task.setReference(target);
  task.resetCommand();
  Eigen::VectorXd e(task.dim());
  task.error(e);
  const Eigen::Vector3d goal = target * point;
  EXPECT_NEAR(e[0], goal.x() - p.x(), 1e-14);
  EXPECT_NEAR(e[1], goal.z() - p.z(), 1e-14);
  EXPECT_NEAR(e[2], w.y(), 1e-12);
  EXPECT_NEAR(e[3], w.z(), 1e-12);
}

TEST(PoseTask, RotationErrorIsTheBodyRotationVectorUpToHalfATurn) {
  const wbik::Model& model = wbik_test::smallTree();
  wbik::Data data(model);
  std::mt19937 rng(13);
  PoseTask task(model, "r_tip", Eigen::Vector3d::Zero(), "pelvis");
  wbik_test::evaluate(model, data, task, wbik_test::randomConfiguration(model, rng));
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  for (double angle : {0.0, 1e-9, 0.2, 2.5, M_PI - 1e-6, M_PI}) {
    task.setRotationReference(Eigen::Matrix3d(task.rotation() * Eigen::AngleAxisd(angle, axis)));
    task.resetCommand();
    Eigen::VectorXd e(6);
    task.error(e);
    ASSERT_TRUE(e.allFinite()) << angle;
    EXPECT_NEAR(e.tail<3>().norm(), angle, 1e-9);
    EXPECT_LT((task.rotation() * exponential(e.tail<3>()) - task.rotationCommand()).norm(), 1e-9);
  }
}

TEST(PoseTask, ErrorDecreasesAlongTheJacobian) {
  // At the reference, d(error)/dq = -J: the rows are the derivatives of the error they drive.
  const wbik::Model& model = wbik_test::smallTree();
  wbik::Data data(model);
  std::mt19937 rng(17);
  for (const Variant& v : smallTreeVariants()) {
    PoseTask task(model, v.frame, v.point, v.expressed_in, v.position_axes, v.rotation_axes);
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    const Eigen::MatrixXd J = wbik_test::evaluate(model, data, task, q);
    task.setReference(task.value());
    task.setRotationReference(task.rotation());
    task.resetCommand();
    const Eigen::MatrixXd de = wbik_test::manifoldFiniteDifferenceJacobian(
        model,
        [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
          wbik_test::evaluate(model, data, task, x);
          Eigen::VectorXd e(task.dim());
          task.error(e);
          return e;
        },
        q);
    EXPECT_LT((de + J).cwiseAbs().maxCoeff(), 1e-6) << task.name();
  }
}

TEST(PoseTask, PseudoInverseLoopReachesReachableTargets) {
  const wbik::Model& model = wbik_test::smallTree();
  std::mt19937 rng(19);
  wbik::Data data(model);
  for (const Variant& v : {smallTreeVariants()[0], smallTreeVariants()[1]}) {
    PoseTask task(model, v.frame, v.point, v.expressed_in, v.position_axes, v.rotation_axes);
    for (int trial = 0; trial < 10; ++trial) {
      wbik_test::evaluate(model, data, task, wbik_test::randomConfiguration(model, rng));
      task.setReference(task.value());
      task.setRotationReference(task.rotation());
      task.resetCommand();
      Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
      EXPECT_LT(wbik_test::driveToTarget(model, task, q), 1e-9) << task.name();
    }
  }
}

TEST(PoseTask, FreeRotationAxisIsLeftFreeAndTheOthersReached) {
  // Rows x and y of the rotation only: the reached frame's z axis is the command's, its rotation
  // about z whatever the start gave.
  const wbik::Model& model = wbik_test::smallTree();
  std::mt19937 rng(23);
  wbik::Data data(model);
  PoseTask task(model, "l_tip", Eigen::Vector3d::Zero(), "", Axes(), Axes{Axis::X, Axis::Y});
  int rotated_about_z = 0;
  for (int trial = 0; trial < 10; ++trial) {
    wbik_test::evaluate(model, data, task, wbik_test::randomConfiguration(model, rng));
    const Eigen::Matrix3d target = task.rotation();
    task.setReference(task.value());
    task.setRotationReference(target);
    task.resetCommand();
    Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    ASSERT_LT(wbik_test::driveToTarget(model, task, q), 1e-9);
    EXPECT_LT((task.rotation().col(2) - target.col(2)).norm(), 1e-8);
    rotated_about_z += (task.rotation() - target).norm() > 1e-3;
  }
  EXPECT_GT(rotated_about_z, 5);  // the free rotation really is free
}

TEST(PoseTask, SolverClosedLoopConvergesOnAsimo) {
  if (!wbik_test::haveAsimo()) GTEST_SKIP() << "models/asimo21.urdf not present";
  const wbik::Model& model = wbik_test::asimo();
  wbik::TaskSet tasks;
  auto& hand = tasks.add<PoseTask>(model, "r_hand");  // the arm alone has 5 coordinates
  const wbik::JointLimitCost cost(model);
  wbik::Solver solver(model, tasks, &cost);
  wbik::Data data(model);
  Eigen::VectorXd q = model.zeroPoints();
  wbik::forwardKinematics(model, data, q);
  Eigen::MatrixXd J(hand.dim(), model.nv());
  hand.update(model, data, J);
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.linear() = hand.rotation() * Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized());
  target.translation() = hand.position() + Eigen::Vector3d(0.05, -0.03, 0.04);
  hand.setReference(target);
  for (int k = 0; k < 3000; ++k)
    ASSERT_TRUE(solver.step(data, q, 1e-3).ok());
  wbik::forwardKinematics(model, data, q);
  hand.update(model, data, J);
  hand.resetCommand();
  Eigen::VectorXd e(6);
  hand.error(e);
  EXPECT_LT(e.norm(), 1e-6);
}

TEST(PoseTask, BoxIntervalDisplacesThePositionPart) {
  // The position part is the VectorTask command: a box interval binds to it.
  const wbik::Model& model = wbik_test::smallTree();
  wbik::TaskSet tasks;
  auto& task = tasks.add<PoseTask>(model, "l_tip", Eigen::Vector3d::Zero(), "", Axes(),
                                   Axes{Axis::X, Axis::Y});
  EXPECT_NO_THROW(
      tasks.attachInterval<wbik::BoxInterval>(task, Eigen::Vector3d(0.01, 0.02, 0.0), 0.1, 1e-3));
}

TEST(PoseTask, BadArgumentsAreRejected) {
  const wbik::Model& model = wbik_test::smallTree();
  EXPECT_THROW(PoseTask(model, "l_tipp"), wbik::ModelError);
  EXPECT_THROW(PoseTask(model, "l_tip", Eigen::Vector3d::Zero(), "torsoo"), wbik::ModelError);
  EXPECT_THROW(PoseTask(model, "l_tip", Eigen::Vector3d::Zero(), "l_tip"), std::invalid_argument);
  EXPECT_THROW(PoseTask(model, ""), std::invalid_argument);  // the world in the world
  EXPECT_THROW(PoseTask(model, "l_tip", Eigen::Vector3d(NAN, 0, 0)), std::invalid_argument);
  PoseTask task(model, "l_tip");
  EXPECT_THROW(task.setRotationReference(Eigen::Matrix3d(2.0 * Eigen::Matrix3d::Identity())),
               std::invalid_argument);
  EXPECT_THROW(task.setRotationReference(Eigen::Quaterniond(0, 0, 0, 0)), std::invalid_argument);
  task.setRotationReference(Eigen::Quaterniond(NAN, 0, 0, 1));
  EXPECT_FALSE(task.referenceIsValid());
  task.setRotationReference(Eigen::Matrix3d::Identity());
  EXPECT_TRUE(task.referenceIsValid());
  task.setReference(Eigen::Vector3d(NAN, 0, 0));
  EXPECT_FALSE(task.referenceIsValid());
}

TEST(PoseTask, UpdateAndErrorDoNotAllocate) {
  const wbik::Model& model = wbik_test::smallTree();
  wbik::Data data(model);
  PoseTask task(model, "l_tip", Eigen::Vector3d(0.01, 0, 0), "r_tip", Axes(),
                Axes{Axis::X, Axis::Z});
  Eigen::MatrixXd J(task.dim(), model.nv());
  Eigen::VectorXd e(task.dim());
  Eigen::VectorXd q = model.zeroPoints();
  wbik_test::AllocationScope scope;
  for (int k = 0; k < 100; ++k) {
    q[0] += 1e-3;
    wbik::forwardKinematics(model, data, q);
    task.update(model, data, J);
    task.resetCommand();
    task.error(e);
  }
  EXPECT_EQ(scope.count(), 0);
}

}  // namespace
