#include "wbik/tasks/look_at_task.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "support/allocation_counter.hpp"
#include "support/task_test_helpers.hpp"
#include "support/test_support.hpp"
#include "wbik/errors.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/solver.hpp"
#include "wbik/task_set.hpp"
#include "wbik/tasks/pose_task.hpp"
#include "wbik/tasks/position_task.hpp"
#include "wbik/urdf.hpp"

namespace {

using wbik::FramePoint;
using wbik::GazeAlignment;
using wbik::LookAtTask;

const wbik::Model* sharedModel(const std::string& file) {
  const std::string path = wbik_test::sharedUrdfDir() + "/" + file;
  if (!std::filesystem::exists(path)) return nullptr;
  return new wbik::Model(wbik::loadUrdfFile(path));  // once per test, kept for its duration
}

// The line of sight and the body axis from the frame poses alone.
struct Geometry {
  Eigen::Vector3d axis, sight;
};
Geometry independent(const wbik::Model& model, const wbik::Data& data, const std::string& frame,
                     const Eigen::Vector3d& body_axis, const Eigen::Vector3d& eye,
                     const std::vector<FramePoint>& targets, const Eigen::Vector3d& reference) {
  const Eigen::Isometry3d& T = data.frame_pose[std::size_t(model.frameIndex(frame))];
  Eigen::Vector3d target = reference;
  for (const FramePoint& t : targets)
    target +=
        (t.frame.empty() ? t.point
                         : data.frame_pose[std::size_t(model.frameIndex(t.frame))] * t.point) /
        double(targets.size());
  return {T.linear() * body_axis, (target - T * eye).normalized()};
}

// Checks both rows against central differences of independent quantities: with w = w_a - w_d
// the angular velocity of the body axis relative to the line of sight (w_d = d x d_dot, no spin
// about d), the rows are x.w and y.w, and a x (a_dot - w_d x a) = the part of w orthogonal to a.
// The angle's derivative is -row y.
double maxJacobianError(const wbik::Model& model, LookAtTask& task, unsigned seed,
                        int samples = 50) {
  std::mt19937 rng(seed);
  wbik::Data data(model);
  double worst = 0.0;
  int regular = 0;
  for (int s = 0; s < samples; ++s) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    const Eigen::MatrixXd J = wbik_test::evaluate(model, data, task, q);
    if (task.alignment() != GazeAlignment::Regular || task.angle() > 3.0) continue;
    ++regular;
    const Eigen::Matrix3d aux = task.auxiliaryRotation();
    const Eigen::Vector3d a = task.currentAxis(), d = task.lineOfSight();
    auto fd = [&](auto value) {
      return wbik_test::manifoldFiniteDifferenceJacobian(
          model,
          [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
            wbik_test::evaluate(model, data, task, x);
            return value();
          },
          q);
    };
    const Eigen::MatrixXd a_dot = fd([&]() -> Eigen::VectorXd { return task.currentAxis(); });
    const Eigen::MatrixXd d_dot = fd([&]() -> Eigen::VectorXd { return task.lineOfSight(); });
    const Eigen::MatrixXd phi_dot =
        fd([&]() -> Eigen::VectorXd { return Eigen::VectorXd::Constant(1, task.angle()); });
    Eigen::MatrixXd expected(2, model.nv());
    for (int c = 0; c < model.nv(); ++c) {
      const Eigen::Vector3d w_d = d.cross(Eigen::Vector3d(d_dot.col(c)));
      const Eigen::Vector3d w = a.cross(Eigen::Vector3d(a_dot.col(c)) - w_d.cross(a));
      expected(0, c) = aux.row(0).dot(w);
      expected(1, c) = aux.row(1).dot(w);
    }
    worst = std::max(worst, (J - expected).cwiseAbs().maxCoeff());
    worst = std::max(worst, (phi_dot.row(0) + J.row(1)).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(regular, samples / 2) << task.name();
  return worst;
}

TEST(LookAtTask, JacobianMatchesFiniteDifferencesOnSmallTree) {
  const wbik::Model& model = wbik_test::smallTree();
  const Eigen::Vector3d eye(0.02, 0.01, 0.03), axis(0.2, 0.1, 1.0);
  // A world point, a point on another branch, the midpoint of both hands' tips, the world
  // origin given as a frame "" plus an offset, and a point on the looking frame's own chain.
  LookAtTask world(model, "head", axis, eye);
  world.setReference(Eigen::Vector3d(1.0, 0.3, 0.4));
  LookAtTask other(model, "head", axis, eye, {{"r_tip", Eigen::Vector3d(0.01, 0.0, 0.02)}});
  LookAtTask midpoint(model, "head", axis, eye, {{"l_tip"}, {"r_tip"}});
  midpoint.setReference(Eigen::Vector3d(0.0, 0.0, 0.05));
  LookAtTask mixed(model, "l_tip", Eigen::Vector3d::UnitX(), Eigen::Vector3d::Zero(),
                   {{"", Eigen::Vector3d(0.5, -0.5, 1.0)}, {"head"}});
  LookAtTask own_chain(model, "r_tool", Eigen::Vector3d::UnitY(), eye, {{"r_upper"}});
  for (LookAtTask* task : {&world, &other, &midpoint, &mixed, &own_chain}) {
    task->resetCommand();
    EXPECT_LT(maxJacobianError(model, *task, 3), 1e-6) << task->name();
  }
}

TEST(LookAtTask, JacobianMatchesFiniteDifferencesOnAsimo) {
  if (!wbik_test::haveAsimo()) GTEST_SKIP() << "models/asimo21.urdf not present";
  const wbik::Model& model = wbik_test::asimo();
  LookAtTask hands(model, "head_camera", Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero(),
                   {{"l_hand_ref"}, {"r_hand_ref"}});
  hands.resetCommand();
  EXPECT_LT(maxJacobianError(model, hands, 5), 1e-6);
}

TEST(LookAtTask, JacobianMatchesFiniteDifferencesOnTalos) {
  const wbik::Model* model = sharedModel("talos_full_v2.urdf");
  if (!model) GTEST_SKIP() << "shared/urdf/talos_full_v2.urdf not present";
  LookAtTask gaze(*model, "rgbd_optical_frame", Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero(),
                  {{"gripper_left_base_link"}, {"gripper_right_base_link"}});
  gaze.resetCommand();
  EXPECT_LT(maxJacobianError(*model, gaze, 7), 1e-6);
  delete model;
}

TEST(LookAtTask, ValuesAgreeWithTheFramePoses) {
  const wbik::Model& model = wbik_test::smallTree();
  wbik::Data data(model);
  std::mt19937 rng(11);
  const Eigen::Vector3d eye(0.02, 0.01, 0.03), axis = Eigen::Vector3d(0.2, 0.1, 1.0);
  const std::vector<FramePoint> targets{{"l_tip", Eigen::Vector3d(0.01, 0, 0)}, {"r_tip"}};
  LookAtTask task(model, "head", axis, eye, targets);
  const Eigen::Vector3d offset(0.0, 0.1, 0.2);
  task.setReference(offset);
  task.resetCommand();
  for (int s = 0; s < 20; ++s) {
    wbik_test::evaluate(model, data, task, wbik_test::randomConfiguration(model, rng));
    const Geometry g = independent(model, data, "head", axis.normalized(), eye, targets, offset);
    EXPECT_LT((task.currentAxis() - g.axis).norm(), 1e-14);
    EXPECT_LT((task.lineOfSight() - g.sight).norm(), 1e-14);
    EXPECT_NEAR(task.angle(), std::acos(std::clamp(g.axis.dot(g.sight), -1.0, 1.0)), 1e-7);
    Eigen::Vector2d e;
    task.error(e);
    EXPECT_EQ(e[0], 0.0);
    EXPECT_EQ(e[1], task.angle());
    // The auxiliary frame: z the body axis, y orthogonal to both axis and line of sight.
    const Eigen::Matrix3d& aux = task.auxiliaryRotation();
    EXPECT_LT((aux * aux.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(aux.row(1).dot(g.sight), 0.0, 1e-12);
    EXPECT_LT((aux.row(2).transpose() - g.axis).norm(), 1e-14);
  }
}

TEST(LookAtTask, SingularCasesStayFinite) {
  const wbik::Model& model = wbik_test::smallTree();
  wbik::Data data(model);
  const Eigen::VectorXd q = model.zeroPoints();
  Eigen::MatrixXd J(2, model.nv());
  Eigen::Vector2d e;
  wbik::forwardKinematics(model, data, q);
  const Eigen::Isometry3d& head = data.frame_pose[std::size_t(model.frameIndex("head"))];
  LookAtTask task(model, "head", Eigen::Vector3d::UnitZ());
  // Straight ahead, straight behind, at the eye, and a non-finite target.
  const std::vector<std::pair<Eigen::Vector3d, GazeAlignment>> cases{
      {head * Eigen::Vector3d(0, 0, 2), GazeAlignment::Aligned},
      {head * Eigen::Vector3d(0, 0, -2), GazeAlignment::Opposite},
      {head.translation(), GazeAlignment::TargetAtEye},
      {Eigen::Vector3d(NAN, 0, 0), GazeAlignment::TargetAtEye}};
  for (const auto& [target, expected] : cases) {
    task.setReference(target);
    task.resetCommand();
    task.update(model, data, J);
    task.error(e);
    EXPECT_EQ(task.alignment(), expected);
    EXPECT_TRUE(J.allFinite());
    EXPECT_TRUE(e.allFinite());
    EXPECT_NEAR(e[1], expected == GazeAlignment::Opposite ? M_PI : 0.0, 1e-9);
  }
  EXPECT_FALSE(task.referenceIsValid());
}

TEST(LookAtTask, PseudoInverseLoopAimsTheAxisAtTheTarget) {
  const wbik::Model& model = wbik_test::smallTree();
  std::mt19937 rng(19);
  LookAtTask task(model, "l_tip", Eigen::Vector3d::UnitX(), Eigen::Vector3d::Zero(), {{"r_tip"}});
  task.resetCommand();
  int reached = 0;
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    reached += wbik_test::driveToTarget(model, task, q, 100) < 1e-9;
  }
  EXPECT_EQ(reached, 10);
}

TEST(LookAtTask, SolverGazesAtTheMidpointOfTheHandsWhileTheyMove) {
  // ASIMO: both hands follow moving targets while the head camera keeps them in the middle of
  // its view; the gaze error is the task error the solver drives.
  if (!wbik_test::haveAsimo()) GTEST_SKIP() << "models/asimo21.urdf not present";
  const wbik::Model& model = wbik_test::asimo();
  wbik::TaskSet tasks;
  auto& left = tasks.add<wbik::PositionTask>(model, "l_hand_ref");
  auto& right = tasks.add<wbik::PositionTask>(model, "r_hand_ref");
  tasks.add<LookAtTask>(model, "head_camera", Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero(),
                        std::vector<FramePoint>{{"l_hand_ref"}, {"r_hand_ref"}});
  const wbik::JointLimitCost cost(model);
  wbik::Solver solver(model, tasks, &cost);
  wbik::Data data(model);
  Eigen::VectorXd q = model.zeroPoints();
  wbik::forwardKinematics(model, data, q);
  const Eigen::Vector3d l0 =
      data.frame_pose[std::size_t(model.frameIndex("l_hand_ref"))].translation();
  const Eigen::Vector3d r0 =
      data.frame_pose[std::size_t(model.frameIndex("r_hand_ref"))].translation();
  const std::vector<FramePoint> hands{{"l_hand_ref"}, {"r_hand_ref"}};
  auto gazeError = [&]() {
    const Geometry g = independent(model, data, "head_camera", Eigen::Vector3d::UnitZ(),
                                   Eigen::Vector3d::Zero(), hands, Eigen::Vector3d::Zero());
    return std::acos(std::min(1.0, g.axis.dot(g.sight)));
  };
  const double start_angle = gazeError();
  double worst_late = 0.0;
  const double dt = 1e-2;
  for (int k = 0; k < 400; ++k) {
    const double t = k * dt, s = std::sin(0.5 * t);
    left.setReference(Eigen::Vector3d(l0 + Eigen::Vector3d(0.1 * s, 0.0, 0.05 * s)));
    right.setReference(Eigen::Vector3d(r0 + Eigen::Vector3d(0.1 * s, 0.05 * s, 0.0)));
    ASSERT_TRUE(solver.step(data, q, dt).ok());
    wbik::forwardKinematics(model, data, q);
    if (k >= 100) worst_late = std::max(worst_late, gazeError());
  }
  // Start: the camera looks ahead, the hands are below it (1.21 rad); after 1 s of the 4 s the
  // camera has them in the middle of its view, moving.
  std::printf("gaze: start %.4f rad, worst after 1 s %.3g rad\n", start_angle, worst_late);
  EXPECT_GT(start_angle, 0.3);
  EXPECT_LT(worst_late, 3e-6);  // measured 3.0e-7 rad
}

TEST(LookAtTask, BadArgumentsAreRejected) {
  const wbik::Model& model = wbik_test::smallTree();
  EXPECT_THROW(LookAtTask(model, "hed", Eigen::Vector3d::UnitZ()), wbik::ModelError);
  EXPECT_THROW(LookAtTask(model, "", Eigen::Vector3d::UnitZ()), std::invalid_argument);
  EXPECT_THROW(LookAtTask(model, "head", Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(LookAtTask(model, "head", Eigen::Vector3d::UnitZ(), Eigen::Vector3d(NAN, 0, 0)),
               std::invalid_argument);
  EXPECT_THROW(
      LookAtTask(model, "head", Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero(), {{"l_tipp"}}),
      wbik::ModelError);
  wbik::LookAtOptions options;
  options.singular_angle = 0.5;
  EXPECT_THROW(
      LookAtTask(model, "head", Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero(), {}, options),
      std::invalid_argument);
}

TEST(LookAtTask, SolverStepsWithPoseAndGazeDoNotAllocate) {
  const wbik::Model& model = wbik_test::smallTree();
  wbik::TaskSet tasks;
  auto& hand = tasks.add<wbik::PoseTask>(model, "l_tip", Eigen::Vector3d::Zero(), "", wbik::Axes(),
                                         wbik::Axes{wbik::Axis::X, wbik::Axis::Y});
  auto& gaze =
      tasks.add<LookAtTask>(model, "head", Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero(),
                            std::vector<FramePoint>{{"l_tip"}, {"r_tip"}});
  const wbik::JointLimitCost cost(model);
  wbik::Solver solver(model, tasks, &cost);
  wbik::Data data(model);
  Eigen::VectorXd q = model.zeroPoints();
  wbik::forwardKinematics(model, data, q);
  Eigen::Isometry3d target = data.frame_pose[std::size_t(model.frameIndex("l_tip"))];
  wbik_test::AllocationScope scope;
  for (int k = 0; k < 200; ++k) {
    target.translation().x() += 1e-4;
    hand.setReference(target);
    gaze.setReference(Eigen::Vector3d(0.0, 0.0, 1e-4 * k));
    ASSERT_TRUE(solver.step(data, q, 1e-3).ok());
  }
  EXPECT_EQ(scope.count(), 0);
}

}  // namespace
