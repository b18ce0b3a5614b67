#include "wbik/tasks/orientation_task.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "support/task_test_helpers.hpp"
#include "support/test_support.hpp"
#include "wbik/errors.hpp"

namespace {

using wbik::OrientationTask;

struct Variant {
  std::string frame, expressed_in;
};

std::vector<Variant> smallTreeVariants() {
  return {{"l_tip", ""},      {"l_tip", "ground"}, {"l_tip", "torso"}, {"l_tip", "l_lower"},
          {"l_tip", "r_tip"}, {"r_tool", "head"},  {"pelvis", ""}};
}

// The loop is local: between l_tip and torso, or r_tool and head, only two revolute joints turn,
// so a far start may stall; drive only the chains with three rotations or more.
std::vector<Variant> smallTreeRedundantVariants() {
  return {{"l_tip", ""},
          {"l_tip", "ground"},
          {"l_tip", "r_tip"},
          {"r_tool", "l_lower"},
          {"pelvis", ""}};
}

std::vector<Variant> asimoVariants() {
  return {{"l_hand", ""},
          {"r_hand", "upper_body"},
          {"head_camera", "heel"},
          {"bottle_tip", "glass_orifice"},
          {"glass_orifice", "head_camera"}};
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

// Central differences of log(R(q) R(q0)^T) at q0 give the relative angular velocity per
// coordinate: what the task's Jacobian rows must be.
double maxJacobianError(const wbik::Model& model, OrientationTask& task) {
  std::mt19937 rng(31);
  wbik::Data data(model);
  double worst = 0.0;
  for (int s = 0; s < 100; ++s) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    const Eigen::MatrixXd J = wbik_test::evaluate(model, data, task, q);
    const Eigen::Matrix3d R0 = task.value();
    const Eigen::MatrixXd fd = wbik_test::manifoldFiniteDifferenceJacobian(
        model,
        [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
          wbik_test::evaluate(model, data, task, x);
          return rotationVector(task.value() * R0.transpose());
        },
        q);
    worst = std::max(worst, (J - fd).cwiseAbs().maxCoeff());
  }
  return worst;
}

TEST(OrientationTask, JacobianMatchesFiniteDifferencesOnSmallTree) {
  const wbik::Model& model = wbik_test::smallTree();
  for (const Variant& v : smallTreeVariants()) {
    OrientationTask task(model, v.frame, v.expressed_in);
    EXPECT_LT(maxJacobianError(model, task), 1e-6) << task.name();
  }
}

TEST(OrientationTask, JacobianMatchesFiniteDifferencesOnAsimo) {
  ASSERT_TRUE(wbik_test::haveAsimo()) << "models/asimo21.urdf is part of the repository";
  const wbik::Model& model = wbik_test::asimo();
  for (const Variant& v : asimoVariants()) {
    OrientationTask task(model, v.frame, v.expressed_in);
    EXPECT_LT(maxJacobianError(model, task), 1e-6) << task.name();
  }
}

TEST(OrientationTask, ValueIsTheFrameRotationInTheReferenceFrame) {
  const wbik::Model& model = wbik_test::smallTree();
  wbik::Data data(model);
  std::mt19937 rng(37);
  OrientationTask world(model, "l_tip"), in_torso(model, "l_tip", "torso");
  const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
  wbik_test::evaluate(model, data, world, q);
  wbik_test::evaluate(model, data, in_torso, q);
  const Eigen::Matrix3d R_tip = data.frame_pose[std::size_t(model.frameIndex("l_tip"))].linear();
  const Eigen::Matrix3d R_torso = data.frame_pose[std::size_t(model.frameIndex("torso"))].linear();
  EXPECT_LT((world.value() - R_tip).norm(), 1e-15);
  EXPECT_LT((R_torso * in_torso.value() - R_tip).norm(), 1e-14);
}

TEST(OrientationTask, ErrorRotatesTheValueOntoTheCommand) {
  // exp([e]x) R = R_cmd, for small, large, half-turn and zero errors.
  const wbik::Model& model = wbik_test::smallTree();
  wbik::Data data(model);
  std::mt19937 rng(41);
  OrientationTask task(model, "r_tip", "pelvis");
  wbik_test::evaluate(model, data, task, wbik_test::randomConfiguration(model, rng));
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  for (double angle : {0.0, 1e-9, 0.2, 2.5, M_PI - 1e-6, M_PI}) {
    const Eigen::Matrix3d target = Eigen::AngleAxisd(angle, axis) * task.value();
    task.setReference(target);
    task.resetCommand();
    Eigen::VectorXd e(3);
    task.error(e);
    ASSERT_TRUE(e.allFinite()) << angle;
    EXPECT_NEAR(e.norm(), angle, 1e-9);
    EXPECT_LT((exponential(e) * task.value() - task.command()).norm(), 1e-9) << angle;
  }
}

TEST(OrientationTask, ErrorDecreasesAlongTheJacobian) {
  // At R = R_cmd, d(error)/dq = -J: following J qdot = k e reduces the error.
  const wbik::Model& model = wbik_test::smallTree();
  wbik::Data data(model);
  std::mt19937 rng(43);
  OrientationTask task(model, "l_tip", "r_tip");
  const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
  const Eigen::MatrixXd J = wbik_test::evaluate(model, data, task, q);
  task.setReference(task.value());
  task.resetCommand();
  const Eigen::MatrixXd de = wbik_test::manifoldFiniteDifferenceJacobian(
      model,
      [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
        wbik_test::evaluate(model, data, task, x);
        Eigen::VectorXd e(3);
        task.error(e);
        return e;
      },
      q);
  EXPECT_LT((de + J).cwiseAbs().maxCoeff(), 1e-6);
}

void expectConvergence(const wbik::Model& model, const std::vector<Variant>& variants) {
  std::mt19937 rng(47);
  wbik::Data data(model);
  for (const Variant& v : variants) {
    OrientationTask task(model, v.frame, v.expressed_in);
    for (int trial = 0; trial < 10; ++trial) {
      wbik_test::evaluate(model, data, task, wbik_test::randomConfiguration(model, rng));
      task.setReference(Eigen::Matrix3d(task.value()));
      task.resetCommand();
      Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
      EXPECT_LT(wbik_test::driveToTarget(model, task, q), 1e-9) << task.name();
    }
  }
}

TEST(OrientationTask, PseudoInverseLoopReachesReachableTargets) {
  expectConvergence(wbik_test::smallTree(), smallTreeRedundantVariants());
}

TEST(OrientationTask, PseudoInverseLoopReachesReachableTargetsOnAsimo) {
  ASSERT_TRUE(wbik_test::haveAsimo()) << "models/asimo21.urdf is part of the repository";
  expectConvergence(wbik_test::asimo(), asimoVariants());
}

TEST(OrientationTask, ReferenceAsQuaternionOrMatrix) {
  const wbik::Model& model = wbik_test::smallTree();
  OrientationTask task(model, "l_tip");
  EXPECT_EQ(task.reference(), Eigen::Matrix3d::Identity());
  const Eigen::Quaterniond q(0.4, -0.2, 0.7, 0.1);  // not normalised on purpose
  task.setReference(q);
  const Eigen::Matrix3d from_quaternion = task.reference();
  EXPECT_LT((from_quaternion - q.normalized().toRotationMatrix()).norm(), 1e-15);
  task.setReference(q.normalized().toRotationMatrix());
  EXPECT_LT((task.reference() - from_quaternion).norm(), 1e-14);
  EXPECT_TRUE(task.referenceIsValid());
}

TEST(OrientationTask, BadReferencesAreRejectedOrReported) {
  const wbik::Model& model = wbik_test::smallTree();
  OrientationTask task(model, "l_tip");
  EXPECT_THROW(task.setReference(Eigen::Matrix3d(2.0 * Eigen::Matrix3d::Identity())),
               std::invalid_argument);
  EXPECT_THROW(task.setReference(Eigen::Matrix3d(Eigen::Vector3d(1, 1, -1).asDiagonal())),
               std::invalid_argument);  // a reflection
  EXPECT_THROW(task.setReference(Eigen::Quaterniond(0, 0, 0, 0)), std::invalid_argument);
  task.setReference(Eigen::Quaterniond(std::nan(""), 0, 0, 1));
  EXPECT_FALSE(task.referenceIsValid());
  task.setReference(Eigen::Matrix3d::Identity());
  EXPECT_TRUE(task.referenceIsValid());
  task.setReference(Eigen::Matrix3d::Constant(std::nan("")));
  EXPECT_FALSE(task.referenceIsValid());
}

TEST(OrientationTask, UnknownNamesSuggestTheNearestFrame) {
  const wbik::Model& model = wbik_test::smallTree();
  try {
    OrientationTask task(model, "l_tip", "torzo");
    FAIL() << "no exception";
  } catch (const wbik::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("'torso'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(OrientationTask(model, "head", "head"), std::invalid_argument);
}

}  // namespace
