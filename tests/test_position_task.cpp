#include "wbik/tasks/position_task.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "support/task_test_helpers.hpp"
#include "support/test_support.hpp"
#include "wbik/errors.hpp"

namespace {

using wbik::Axes;
using wbik::Axis;
using wbik::PositionTask;

struct Variant {
  std::string frame;
  Eigen::Vector3d point;
  std::string expressed_in;
  Axes axes;
};

// Every kind of reference frame: the world, the fixed root, a common ancestor, the frame's own
// parent link, a link on the other arm, and axis subsets.
std::vector<Variant> smallTreeVariants() {
  const Eigen::Vector3d p(0.05, -0.03, 0.02);
  return {
      {"l_tip", p, "", Axes()},
      {"l_tip", p, "ground", Axes()},
      {"l_tip", p, "torso", Axes()},
      {"l_tip", p, "l_lower", Axes()},
      {"l_tip", p, "r_tip", Axes()},
      {"r_tool", p, "l_hand", Axes()},
      {"pelvis", p, "l_hand", Axes()},
      {"r_tip", p, "", Axes{Axis::X, Axis::Y}},
      {"r_tip", p, "head", Axes{Axis::Z}},
      {"l_hand", p, "pelvis", Axes::fromMask(Axes::kX | Axes::kZ)},
  };
}

// ASIMO's hands, bottle and camera against the world, the heel frame, the upper body, the head
// camera and the other hand.
std::vector<Variant> asimoVariants() {
  const Eigen::Vector3d p(0.02, 0.01, -0.05);
  return {
      {"l_hand_ref", p, "", Axes()},
      {"r_hand_ref", Eigen::Vector3d::Zero(), "heel", Axes()},
      {"r_hand_ref", p, "upper_body", Axes()},
      {"bottle_tip", p, "head_camera", Axes()},
      {"l_hand_ref", p, "r_hand", Axes()},
      {"head_camera", p, "", Axes::horizontal()},
      {"glass_orifice", p, "l_forearm", Axes{Axis::Y, Axis::Z}},
      {"bottle_tip", p, "heel", Axes{Axis::Z}},
  };
}

void expectJacobianMatches(const wbik::Model& model, const std::vector<Variant>& variants) {
  for (const Variant& v : variants) {
    PositionTask task(model, v.frame, v.point, v.expressed_in, v.axes);
    const double error = wbik_test::maxJacobianError(model, task, [&] { return task.value(); });
    EXPECT_LT(error, 1e-6) << task.name();
  }
}

TEST(PositionTask, JacobianMatchesFiniteDifferencesOnSmallTree) {
  expectJacobianMatches(wbik_test::smallTree(), smallTreeVariants());
}

TEST(PositionTask, JacobianMatchesFiniteDifferencesOnAsimo) {
  ASSERT_TRUE(wbik_test::haveAsimo()) << "models/asimo21.urdf is part of the repository";
  expectJacobianMatches(wbik_test::asimo(), asimoVariants());
}

TEST(PositionTask, ValueIsThePointInTheReferenceFrameOnTheSelectedAxes) {
  const wbik::Model& model = wbik_test::smallTree();
  wbik::Data data(model);
  std::mt19937 rng(3);
  const Eigen::Vector3d point(0.1, 0.2, -0.3);
  PositionTask world(model, "l_tip", point);
  PositionTask in_torso(model, "l_tip", point, "torso");
  PositionTask zx(model, "l_tip", point, "torso", Axes{Axis::Z, Axis::X});
  EXPECT_EQ(world.dim(), 3);
  EXPECT_EQ(zx.dim(), 2);
  for (int s = 0; s < 20; ++s) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    wbik_test::evaluate(model, data, world, q);
    wbik_test::evaluate(model, data, in_torso, q);
    const Eigen::MatrixXd J_zx = wbik_test::evaluate(model, data, zx, q);
    const Eigen::Isometry3d& T_tip = data.frame_pose[std::size_t(model.frameIndex("l_tip"))];
    const Eigen::Isometry3d& T_torso = data.frame_pose[std::size_t(model.frameIndex("torso"))];
    EXPECT_LT((world.value() - T_tip * point).norm(), 1e-12);
    // Mapping the torso-frame value back to the world gives the same point.
    EXPECT_LT((T_torso * Eigen::Vector3d(in_torso.value()) - T_tip * point).norm(), 1e-12);
    // Rows always come in x, y, z order.
    EXPECT_DOUBLE_EQ(zx.value()[0], in_torso.value()[0]);
    EXPECT_DOUBLE_EQ(zx.value()[1], in_torso.value()[2]);
    const Eigen::MatrixXd J_full = wbik_test::evaluate(model, data, in_torso, q);
    EXPECT_EQ(J_zx.row(0), J_full.row(0));
    EXPECT_EQ(J_zx.row(1), J_full.row(2));
  }
}

TEST(PositionTask, ErrorIsCommandMinusValue) {
  const wbik::Model& model = wbik_test::smallTree();
  wbik::Data data(model);
  std::mt19937 rng(5);
  PositionTask task(model, "r_tip", Eigen::Vector3d::Zero(), "pelvis", Axes{Axis::X, Axis::Z});
  wbik_test::evaluate(model, data, task, wbik_test::randomConfiguration(model, rng));
  const Eigen::Vector2d target(0.3, -0.1);
  task.setReference(target);
  task.resetCommand();
  Eigen::VectorXd e(2);
  task.error(e);
  EXPECT_LT((e - (target - task.value())).norm(), 1e-15);
  // A displaced command (as an interval sets it) is what the error is measured against.
  task.setCommand(Eigen::Vector2d(0.0, 0.0));
  task.error(e);
  EXPECT_LT((e + task.value()).norm(), 1e-15);
}

void expectConvergence(const wbik::Model& model, const std::vector<Variant>& variants) {
  std::mt19937 rng(11);
  wbik::Data data(model);
  for (const Variant& v : variants) {
    PositionTask task(model, v.frame, v.point, v.expressed_in, v.axes);
    for (int trial = 0; trial < 10; ++trial) {
      wbik_test::evaluate(model, data, task, wbik_test::randomConfiguration(model, rng));
      task.setReference(task.value());
      task.resetCommand();
      Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
      EXPECT_LT(wbik_test::driveToTarget(model, task, q), 1e-9) << task.name();
    }
  }
}

TEST(PositionTask, PseudoInverseLoopReachesReachableTargets) {
  expectConvergence(wbik_test::smallTree(), smallTreeVariants());
}

TEST(PositionTask, PseudoInverseLoopReachesReachableTargetsOnAsimo) {
  ASSERT_TRUE(wbik_test::haveAsimo()) << "models/asimo21.urdf is part of the repository";
  expectConvergence(wbik_test::asimo(), asimoVariants());
}

TEST(PositionTask, UnknownNamesSuggestTheNearestFrame) {
  const wbik::Model& model = wbik_test::smallTree();
  try {
    PositionTask task(model, "l_tipp");
    FAIL() << "no exception";
  } catch (const wbik::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("'l_tip'"), std::string::npos) << e.what();
  }
  try {
    PositionTask task(model, "l_tip", Eigen::Vector3d::Zero(), "torsoo");
    FAIL() << "no exception";
  } catch (const wbik::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("'torso'"), std::string::npos) << e.what();
  }
}

TEST(PositionTask, BadSizesAndValuesAreRejected) {
  const wbik::Model& model = wbik_test::smallTree();
  PositionTask xy(model, "l_tip", Eigen::Vector3d::Zero(), "", Axes::horizontal());
  EXPECT_THROW(xy.setReference(Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_NO_THROW(xy.setReference(Eigen::Vector2d::Zero()));
  EXPECT_THROW(Axes::fromMask(0), std::invalid_argument);
  EXPECT_THROW(Axes::fromMask(8), std::invalid_argument);
  EXPECT_THROW((Axes{Axis::X, Axis::X}), std::invalid_argument);
  EXPECT_THROW(Axes(std::initializer_list<Axis>{}), std::invalid_argument);
  EXPECT_EQ(Axes{}, Axes::all());
  EXPECT_THROW(PositionTask(model, "l_tip", Eigen::Vector3d::Zero(), "l_tip"),
               std::invalid_argument);
  EXPECT_THROW(PositionTask(model, "l_tip", Eigen::Vector3d(0, std::nan(""), 0)),
               std::invalid_argument);
  // A non-finite reference is kept and reported, not thrown: the solver rejects the step.
  xy.setReference(Eigen::Vector2d(std::nan(""), 0.0));
  EXPECT_FALSE(xy.referenceIsValid());
}

}  // namespace
