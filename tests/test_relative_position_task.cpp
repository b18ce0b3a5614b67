#include "wbik/tasks/relative_position_task.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "support/task_test_helpers.hpp"
#include "support/test_support.hpp"
#include "wbik/errors.hpp"
#include "wbik/tasks/position_task.hpp"

namespace {

using wbik::Axes;
using wbik::Axis;
using wbik::RelativePositionTask;

struct Variant {
  std::string frame_b, frame_g, projected_in;
  Axes axes;
};

const Eigen::Vector3d kPointB(0.04, -0.02, 0.03);
const Eigen::Vector3d kPointG(-0.01, 0.05, 0.02);

// Projected into the world, either effector, a common ancestor, a third body and the fixed root.
std::vector<Variant> smallTreeVariants() {
  return {
      {"l_tip", "r_tip", "", Axes()},           {"l_tip", "r_tip", "l_tip", Axes()},
      {"l_tip", "r_tip", "r_tip", Axes()},      {"l_tip", "r_tip", "torso", Axes()},
      {"l_tip", "r_tip", "head", Axes()},       {"l_tip", "r_tip", "ground", Axes()},
      {"l_hand", "l_upper", "r_lower", Axes()}, {"l_tip", "r_tip", "l_hand", Axes::horizontal()},
      {"r_tool", "pelvis", "", Axes{Axis::Z}},
  };
}

// The pouring task's bottle tip minus glass orifice (Section V) in every frame the paper's
// discussion offers: world, heel, upper body, either hand, the head camera.
std::vector<Variant> asimoVariants() {
  return {
      {"bottle_tip", "glass_orifice", "", Axes()},
      {"bottle_tip", "glass_orifice", "heel", Axes()},
      {"bottle_tip", "glass_orifice", "upper_body", Axes()},
      {"bottle_tip", "glass_orifice", "l_hand", Axes()},
      {"bottle_tip", "glass_orifice", "r_hand", Axes()},
      {"bottle_tip", "glass_orifice", "glass_orifice", Axes()},
      {"bottle_tip", "glass_orifice", "head_camera", Axes()},
      {"bottle_tip", "glass_orifice", "", Axes::horizontal()},
      {"l_hand_ref", "r_hand_ref", "r_forearm", Axes{Axis::X, Axis::Z}},
  };
}

void expectJacobianMatches(const wbik::Model& model, const std::vector<Variant>& variants) {
  for (const Variant& v : variants) {
    RelativePositionTask task(model, v.frame_b, kPointB, v.frame_g, kPointG, v.projected_in,
                              v.axes);
    const double error = wbik_test::maxJacobianError(model, task, [&] { return task.value(); });
    EXPECT_LT(error, 1e-6) << task.name();
  }
}

TEST(RelativePositionTask, JacobianMatchesFiniteDifferencesOnSmallTree) {
  expectJacobianMatches(wbik_test::smallTree(), smallTreeVariants());
}

TEST(RelativePositionTask, JacobianMatchesFiniteDifferencesOnAsimo) {
  ASSERT_TRUE(wbik_test::haveAsimo()) << "models/asimo21.urdf is part of the repository";
  expectJacobianMatches(wbik_test::asimo(), asimoVariants());
}

TEST(RelativePositionTask, MovingProjectionFrameNeedsItsRotationTerm) {
  // R_f^T (J_b - J_g) alone, eq. 6 projected without the [d]x J_Rf term, is wrong as soon as f
  // turns with the joints: the finite-difference check must see the difference.
  const wbik::Model& model = wbik_test::smallTree();
  RelativePositionTask task(model, "l_tip", kPointB, "r_tip", kPointG, "torso");
  wbik::PositionTask b(model, "l_tip", kPointB), g(model, "r_tip", kPointG);
  wbik::Data data(model);
  std::mt19937 rng(17);
  const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
  const Eigen::MatrixXd J = wbik_test::evaluate(model, data, task, q);
  const Eigen::MatrixXd J_b = wbik_test::evaluate(model, data, b, q);
  const Eigen::MatrixXd J_g = wbik_test::evaluate(model, data, g, q);
  const Eigen::Matrix3d R_f = data.frame_pose[std::size_t(model.frameIndex("torso"))].linear();
  const Eigen::MatrixXd naive = R_f.transpose() * (J_b - J_g);
  EXPECT_GT((J - naive).cwiseAbs().maxCoeff(), 1e-2);
  EXPECT_LT(wbik_test::jacobianError(model, task, q, [&] { return task.value(); }), 1e-6);
}

TEST(RelativePositionTask, WorldValueAndJacobianAreDifferencesOfThePoints) {
  // Eq. 5 and 6 literally: x_diff = x_b - x_g and J = J_b - J_g.
  const wbik::Model& model = wbik_test::smallTree();
  RelativePositionTask task(model, "l_tip", kPointB, "r_tip", kPointG);
  RelativePositionTask in_head(model, "l_tip", kPointB, "r_tip", kPointG, "head");
  wbik::PositionTask b(model, "l_tip", kPointB), g(model, "r_tip", kPointG);
  wbik::Data data(model);
  std::mt19937 rng(19);
  for (int s = 0; s < 20; ++s) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    const Eigen::MatrixXd J = wbik_test::evaluate(model, data, task, q);
    const Eigen::MatrixXd J_b = wbik_test::evaluate(model, data, b, q);
    const Eigen::MatrixXd J_g = wbik_test::evaluate(model, data, g, q);
    wbik_test::evaluate(model, data, in_head, q);
    EXPECT_LT((task.value() - (b.value() - g.value())).norm(), 1e-14);
    EXPECT_LT((J - (J_b - J_g)).cwiseAbs().maxCoeff(), 1e-14);
    const Eigen::Matrix3d R_head = data.frame_pose[std::size_t(model.frameIndex("head"))].linear();
    EXPECT_LT((R_head * in_head.value() - task.value()).norm(), 1e-14);
  }
}

TEST(RelativePositionTask, OriginsConstructorAndNames) {
  const wbik::Model& model = wbik_test::smallTree();
  RelativePositionTask task(model, "l_tip", "r_tip", "torso", Axes::horizontal());
  EXPECT_EQ(task.dim(), 2);
  EXPECT_EQ(task.pointB(), Eigen::Vector3d::Zero());
  EXPECT_EQ(task.projectionFrame(), model.frameIndex("torso"));
  EXPECT_EQ(task.name(), "relative_position(l_tip - r_tip in torso, xy)");
}

TEST(RelativePositionTask, ErrorIsCommandMinusValue) {
  const wbik::Model& model = wbik_test::smallTree();
  wbik::Data data(model);
  std::mt19937 rng(23);
  RelativePositionTask task(model, "l_tip", kPointB, "r_tip", kPointG, "r_tip");
  wbik_test::evaluate(model, data, task, wbik_test::randomConfiguration(model, rng));
  const Eigen::Vector3d target(0.0, 0.0, 0.2);
  task.setReference(target);
  task.resetCommand();
  Eigen::VectorXd e(3);
  task.error(e);
  EXPECT_LT((e - (target - task.value())).norm(), 1e-15);
}

void expectConvergence(const wbik::Model& model, const std::vector<Variant>& variants) {
  std::mt19937 rng(29);
  wbik::Data data(model);
  for (const Variant& v : variants) {
    RelativePositionTask task(model, v.frame_b, kPointB, v.frame_g, kPointG, v.projected_in,
                              v.axes);
    for (int trial = 0; trial < 10; ++trial) {
      wbik_test::evaluate(model, data, task, wbik_test::randomConfiguration(model, rng));
      task.setReference(task.value());
      task.resetCommand();
      Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
      EXPECT_LT(wbik_test::driveToTarget(model, task, q), 1e-9) << task.name();
    }
  }
}

TEST(RelativePositionTask, PseudoInverseLoopReachesReachableTargets) {
  expectConvergence(wbik_test::smallTree(), smallTreeVariants());
}

TEST(RelativePositionTask, PseudoInverseLoopReachesReachableTargetsOnAsimo) {
  ASSERT_TRUE(wbik_test::haveAsimo()) << "models/asimo21.urdf is part of the repository";
  expectConvergence(wbik_test::asimo(), asimoVariants());
}

TEST(RelativePositionTask, UnknownNamesSuggestTheNearestFrame) {
  const wbik::Model& model = wbik_test::smallTree();
  const auto message = [&](const char* b, const char* g, const char* f) -> std::string {
    try {
      RelativePositionTask task(model, b, g, f);
    } catch (const wbik::ModelError& e) {
      return e.what();
    }
    return "no exception";
  };
  EXPECT_NE(message("l_tpi", "r_tip", "").find("'l_tip'"), std::string::npos);
  EXPECT_NE(message("l_tip", "r_tipp", "").find("'r_tip'"), std::string::npos);
  EXPECT_NE(message("l_tip", "r_tip", "head_").find("'head'"), std::string::npos);
}

TEST(RelativePositionTask, BadSizesAndValuesAreRejected) {
  const wbik::Model& model = wbik_test::smallTree();
  RelativePositionTask z(model, "l_tip", "r_tip", "", Axes{Axis::Z});
  EXPECT_THROW(z.setReference(Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_NO_THROW(z.setReference(Eigen::VectorXd::Constant(1, 0.2)));
  const Eigen::Vector3d nan(std::nan(""), 0.0, 0.0);
  EXPECT_THROW(RelativePositionTask(model, "l_tip", nan, "r_tip", Eigen::Vector3d::Zero()),
               std::invalid_argument);
  EXPECT_THROW(RelativePositionTask(model, "l_tip", Eigen::Vector3d::Zero(), "r_tip", nan),
               std::invalid_argument);
}

}  // namespace
