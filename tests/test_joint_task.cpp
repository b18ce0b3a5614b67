#include "wbik/tasks/joint_task.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "support/task_test_helpers.hpp"
#include "support/test_support.hpp"
#include "wbik/errors.hpp"

namespace {

using wbik::JointTask;

void expectValueAndJacobian(const wbik::Model& model, const std::vector<std::string>& names) {
  JointTask task(model, names);
  ASSERT_EQ(task.dim(), static_cast<int>(names.size()));
  EXPECT_LT(wbik_test::maxJacobianError(model, task, [&] { return task.value(); }), 1e-6);
  wbik::Data data(model);
  std::mt19937 rng(53);
  const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
  wbik_test::evaluate(model, data, task, q);
  for (std::size_t k = 0; k < names.size(); ++k)
    EXPECT_NEAR(task.value()[Eigen::Index(k)], q[model.dofIndex(names[k])], 1e-14) << names[k];
}

TEST(JointTask, ValueIsTheCoordinatesAndJacobianMatchesFiniteDifferences) {
  // The coordinate r_elbow also drives the mimic joint r_wrist: the value must be q, not the
  // mimic's position.
  expectValueAndJacobian(wbik_test::smallTree(), {"r_elbow", "waist", "l_slide"});
}

TEST(JointTask, AFloatingJointsCoordinateIsRefusedWithAHint) {
  // x, y, z, qx, ... of a floating base are no scalar coordinates a joint task could hold.
  for (const char* name : {"base_x", "base_qw"}) {
    try {
      JointTask task(wbik_test::smallTree(), {"waist", name});
      ADD_FAILURE() << name << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("PoseTask"), std::string::npos) << e.what();
    }
  }
}

TEST(JointTask, ValueIsTheCoordinatesAndJacobianMatchesFiniteDifferencesOnAsimo) {
  ASSERT_TRUE(wbik_test::haveAsimo()) << "models/asimo21.urdf is part of the repository";
  const wbik::Model& model = wbik_test::asimo();
  expectValueAndJacobian(model, {"head_tilt", "l_elbow", "ub_z", "heel_rz", "r_wrist"});
  expectValueAndJacobian(model, model.dofNames());
}

TEST(JointTask, WholeBodyPostureCoversEveryCoordinateInOrder) {
  const wbik::Model& model = wbik_test::smallTree();
  // Every coordinate but the floating base's 7 (6 velocity columns), which come first here.
  JointTask task(model);
  ASSERT_EQ(task.dim(), model.nq() - 7);
  ASSERT_EQ(model.nv(), model.nq() - 1);
  for (int i = 0; i < task.dim(); ++i) {
    EXPECT_EQ(task.coordinates()[std::size_t(i)], i + 7);
    EXPECT_EQ(task.columns()[std::size_t(i)], i + 6);
  }
  wbik::Data data(model);
  std::mt19937 rng(59);
  const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
  const Eigen::MatrixXd J = wbik_test::evaluate(model, data, task, q);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(task.dim(), model.nv());
  expected.rightCols(task.dim()).setIdentity();
  EXPECT_EQ(J, expected);
  EXPECT_LT((task.value() - q.tail(task.dim())).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(JointTask, ErrorIsCommandMinusValue) {
  const wbik::Model& model = wbik_test::smallTree();
  wbik::Data data(model);
  std::mt19937 rng(61);
  JointTask task(model, {"l_shoulder", "l_elbow"});
  wbik_test::evaluate(model, data, task, wbik_test::randomConfiguration(model, rng));
  const Eigen::Vector2d target(0.3, -1.2);
  task.setReference(target);
  task.resetCommand();
  Eigen::VectorXd e(2);
  task.error(e);
  EXPECT_LT((e - (target - task.value())).norm(), 1e-15);
}

TEST(JointTask, PseudoInverseLoopReachesTargets) {
  std::mt19937 rng(67);
  const wbik::Model& model = wbik_test::smallTree();
  JointTask task(model, {"r_elbow", "l_slide", "l_shoulder", "waist"});
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd target = wbik_test::randomConfiguration(model, rng);
    task.setReference(
        Eigen::Vector4d(target[model.dofIndex("r_elbow")], target[model.dofIndex("l_slide")],
                        target[model.dofIndex("l_shoulder")], target[model.dofIndex("waist")]));
    task.resetCommand();
    Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    const Eigen::VectorXd start = q;
    EXPECT_LT(wbik_test::driveToTarget(model, task, q, 5), 1e-12);
    // The minimum-norm step leaves the other coordinates alone.
    EXPECT_EQ(q[model.dofIndex("l_elbow")], start[model.dofIndex("l_elbow")]);
  }
}

TEST(JointTask, BadNamesAndSizesAreRejected) {
  const wbik::Model& model = wbik_test::smallTree();
  try {
    JointTask task(model, {"l_elbow", "r_elbw"});
    FAIL() << "no exception";
  } catch (const wbik::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("'r_elbow'"), std::string::npos) << e.what();
  }
  // r_wrist is a mimic joint: it has no coordinate of its own.
  EXPECT_THROW(JointTask(model, {"r_wrist"}), wbik::ModelError);
  EXPECT_THROW(JointTask(model, std::vector<std::string>{}), std::invalid_argument);
  EXPECT_THROW(JointTask(model, {"waist", "l_elbow", "waist"}), std::invalid_argument);
  JointTask task(model, {"waist", "l_elbow"});
  EXPECT_THROW(task.setReference(Eigen::Vector3d::Zero()), std::invalid_argument);
}

}  // namespace
