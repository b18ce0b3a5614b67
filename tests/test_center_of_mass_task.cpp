#include "wbik/tasks/center_of_mass_task.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "support/task_test_helpers.hpp"
#include "support/test_support.hpp"
#include "wbik/errors.hpp"
#include "wbik/model_builder.hpp"

namespace {

using wbik::Axes;
using wbik::Axis;
using wbik::CenterOfMassTask;

const std::vector<Axes>& axisVariants() {
  static const std::vector<Axes> variants{Axes(), Axes::horizontal(), Axes{Axis::Z},
                                          Axes{Axis::X, Axis::Z}};
  return variants;
}

TEST(CenterOfMassTask, JacobianMatchesFiniteDifferencesOnSmallTree) {
  const wbik::Model& model = wbik_test::smallTree();
  for (Axes axes : axisVariants()) {
    CenterOfMassTask task(model, axes);
    EXPECT_LT(wbik_test::maxJacobianError(model, task, [&] { return task.value(); }), 1e-6)
        << task.name();
  }
}

TEST(CenterOfMassTask, JacobianMatchesFiniteDifferencesOnAsimo) {
  ASSERT_TRUE(wbik_test::haveAsimo()) << "models/asimo21.urdf is part of the repository";
  const wbik::Model& model = wbik_test::asimo();
  for (Axes axes : axisVariants()) {
    CenterOfMassTask task(model, axes);
    EXPECT_LT(wbik_test::maxJacobianError(model, task, [&] { return task.value(); }), 1e-6)
        << task.name();
  }
}

// The textbook sums, link by link, with one point Jacobian per link.
void expectTextbookSums(const wbik::Model& model) {
  CenterOfMassTask task(model);
  wbik::Data data(model);
  std::mt19937 rng(71);
  for (int s = 0; s < 20; ++s) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    const Eigen::MatrixXd J = wbik_test::evaluate(model, data, task, q);
    double mass = 0.0;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    Eigen::MatrixXd J_sum = Eigen::MatrixXd::Zero(3, model.nv());
    Eigen::Matrix3Xd J_link(3, model.nv());
    for (int f = 0; f < model.numFrames(); ++f) {
      const wbik::Frame& frame = model.frame(f);
      if (frame.type != wbik::FrameType::Body) continue;
      mass += frame.mass;
      moment += frame.mass * wbik::framePoint(data, f, frame.center_of_mass);
      wbik::pointJacobian(model, data, f, frame.center_of_mass, J_link);
      J_sum += frame.mass * J_link;
    }
    EXPECT_NEAR(task.totalMass(), mass, 1e-12);
    EXPECT_LT((task.value() - moment / mass).norm(), 1e-12);
    EXPECT_LT((J - J_sum / mass).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(CenterOfMassTask, MatchesTheSumOverLinks) {
  expectTextbookSums(wbik_test::smallTree());
}

TEST(CenterOfMassTask, MatchesTheSumOverLinksOnAsimo) {
  ASSERT_TRUE(wbik_test::haveAsimo()) << "models/asimo21.urdf is part of the repository";
  expectTextbookSums(wbik_test::asimo());
}

TEST(CenterOfMassTask, HorizontalPartIsTheXYOfTheFullCentre) {
  const wbik::Model& model = wbik_test::smallTree();
  CenterOfMassTask full(model), xy(model, Axes::horizontal());
  EXPECT_EQ(xy.dim(), 2);
  EXPECT_EQ(xy.name(), "center_of_mass(xy)");
  wbik::Data data(model);
  std::mt19937 rng(73);
  const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
  const Eigen::MatrixXd J_full = wbik_test::evaluate(model, data, full, q);
  const Eigen::MatrixXd J_xy = wbik_test::evaluate(model, data, xy, q);
  EXPECT_EQ(xy.value(), full.value().head<2>());
  EXPECT_EQ(J_xy, J_full.topRows<2>());
  EXPECT_EQ(xy.centerOfMass(), full.value());
}

TEST(CenterOfMassTask, ErrorIsCommandMinusValue) {
  const wbik::Model& model = wbik_test::smallTree();
  wbik::Data data(model);
  std::mt19937 rng(79);
  CenterOfMassTask task(model, Axes::horizontal());
  wbik_test::evaluate(model, data, task, wbik_test::randomConfiguration(model, rng));
  const Eigen::Vector2d target(0.05, -0.02);
  task.setReference(target);
  task.resetCommand();
  Eigen::VectorXd e(2);
  task.error(e);
  EXPECT_LT((e - (target - task.value())).norm(), 1e-15);
}

void expectConvergence(const wbik::Model& model) {
  std::mt19937 rng(83);
  wbik::Data data(model);
  for (Axes axes : axisVariants()) {
    CenterOfMassTask task(model, axes);
    for (int trial = 0; trial < 10; ++trial) {
      wbik_test::evaluate(model, data, task, wbik_test::randomConfiguration(model, rng));
      task.setReference(task.value());
      task.resetCommand();
      Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
      EXPECT_LT(wbik_test::driveToTarget(model, task, q), 1e-9) << task.name();
    }
  }
}

TEST(CenterOfMassTask, PseudoInverseLoopReachesReachableTargets) {
  expectConvergence(wbik_test::smallTree());
}

TEST(CenterOfMassTask, PseudoInverseLoopReachesReachableTargetsOnAsimo) {
  ASSERT_TRUE(wbik_test::haveAsimo()) << "models/asimo21.urdf is part of the repository";
  expectConvergence(wbik_test::asimo());
}

TEST(CenterOfMassTask, MasslessModelIsAModelError) {
  wbik::ModelBuilder b;
  b.addLink({"base"}).addLink({"arm"});
  wbik::JointSpec j;
  j.name = "shoulder";
  j.parent = "base";
  j.child = "arm";
  j.axis = Eigen::Vector3d::UnitZ();
  j.lower = -1.0;
  j.upper = 1.0;
  b.addJoint(j);
  const wbik::Model model = b.build();
  try {
    CenterOfMassTask task(model);
    FAIL() << "no exception";
  } catch (const wbik::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("no mass"), std::string::npos) << e.what();
  }
}

TEST(CenterOfMassTask, MassOnTheFixedRootCountsInTheValueOnly) {
  // A root link with mass pulls the centre towards the origin but does not move with q.
  wbik::ModelBuilder b;
  b.addLink({"base", 3.0, Eigen::Vector3d::Zero()}).addLink({"arm", 1.0, Eigen::Vector3d(1, 0, 0)});
  wbik::JointSpec j;
  j.name = "shoulder";
  j.parent = "base";
  j.child = "arm";
  j.axis = Eigen::Vector3d::UnitZ();
  j.lower = -2.0;
  j.upper = 2.0;
  b.addJoint(j);
  const wbik::Model model = b.build();
  CenterOfMassTask task(model);
  wbik::Data data(model);
  const double angle = 0.7;
  const Eigen::MatrixXd J =
      wbik_test::evaluate(model, data, task, Eigen::VectorXd::Constant(1, angle));
  const Eigen::Vector3d expected(std::cos(angle) / 4.0, std::sin(angle) / 4.0, 0.0);
  EXPECT_LT((task.value() - expected).norm(), 1e-15);
  EXPECT_LT((J.col(0) - Eigen::Vector3d(-expected.y(), expected.x(), 0.0)).norm(), 1e-15);
  EXPECT_THROW(task.setReference(Eigen::Vector2d::Zero()), std::invalid_argument);
}

}  // namespace
