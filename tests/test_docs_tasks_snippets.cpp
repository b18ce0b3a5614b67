// The code snippets of docs/tasks.md, compiled and run so that they cannot rot. Each lies between
// "BEGIN SNIPPET name" and "END SNIPPET name" comments and must equal the block that follows
// "<!-- snippet: name -->" in the document (the last test checks that).

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "support/doc_snippets.hpp"
#include "support/test_support.hpp"
#include "wbik/tasks/center_of_mass_task.hpp"
#include "wbik/tasks/joint_task.hpp"
#include "wbik/tasks/orientation_task.hpp"
#include "wbik/tasks/position_task.hpp"
#include "wbik/tasks/relative_position_task.hpp"
#include "wbik/wbik.hpp"

namespace {

const wbik::Model& model() {
  return wbik_test::asimo();
}

Eigen::VectorXd someConfiguration() {
  std::mt19937 rng(107);
  return wbik_test::randomConfiguration(model(), rng, 0.1);
}

TEST(DocsTasksSnippets, Position) {
  const wbik::Model& model = ::model();
  const Eigen::VectorXd q = someConfiguration();
  // BEGIN SNIPPET position
  // The left hand reference point in world coordinates, and in the upper body's coordinates.
  wbik::PositionTask hand(model, "l_hand_ref");
  wbik::PositionTask hand_in_body(model, "l_hand_ref", Eigen::Vector3d::Zero(), "upper_body");
  // A point 0.5 m ahead of the camera, horizontal part only: 2 rows.
  wbik::PositionTask gaze_point(model, "head_camera", Eigen::Vector3d(0.0, 0.0, 0.5), "",
                                wbik::Axes{wbik::Axis::X, wbik::Axis::Y});

  hand.setReference(Eigen::Vector3d(0.35, 0.2, 0.9));
  hand.resetCommand();  // the solver does this each step; intervals may then move the command

  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  Eigen::MatrixXd J(hand.dim(), model.nv());
  hand.update(model, data, J);  // caches hand.value(), writes the 3 x nv Jacobian
  Eigen::VectorXd e(hand.dim());
  hand.error(e);  // command - value
  // END SNIPPET position
  EXPECT_EQ(gaze_point.dim(), 2);
  EXPECT_LT((e - (Eigen::Vector3d(0.35, 0.2, 0.9) - hand.value())).norm(), 1e-15);
  EXPECT_LT(
      (hand.value() - data.frame_pose[std::size_t(model.frameIndex("l_hand_ref"))].translation())
          .norm(),
      1e-15);
  Eigen::MatrixXd J_body(3, model.nv());
  hand_in_body.update(model, data, J_body);
  EXPECT_EQ(J_body.col(model.dofIndex("heel_x")), Eigen::Vector3d::Zero());
}

TEST(DocsTasksSnippets, RelativePosition) {
  const wbik::Model& model = ::model();
  const Eigen::VectorXd q = someConfiguration();
  // BEGIN SNIPPET relative_position
  // The pouring task's x_diff = x_b - x_g (eq. 5): the bottle tip 0.2 m above the glass orifice.
  wbik::RelativePositionTask pour(model, "bottle_tip", "glass_orifice");
  pour.setReference(Eigen::Vector3d(0.0, 0.0, 0.2));
  // The same difference seen from the glass hand, and its horizontal part seen by the camera.
  wbik::RelativePositionTask in_glass_hand(model, "bottle_tip", "glass_orifice", "r_hand");
  wbik::RelativePositionTask seen(model, "bottle_tip", Eigen::Vector3d::Zero(), "glass_orifice",
                                  Eigen::Vector3d::Zero(), "head_camera", wbik::Axes::horizontal());

  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  Eigen::MatrixXd J(pour.dim(), model.nv());
  pour.update(model, data, J);  // J = J_b - J_g (eq. 6)
  // END SNIPPET relative_position
  EXPECT_EQ(seen.dim(), 2);
  Eigen::MatrixXd J_hand(3, model.nv());
  in_glass_hand.update(model, data, J_hand);
  const Eigen::Matrix3d R = data.frame_pose[std::size_t(model.frameIndex("r_hand"))].linear();
  EXPECT_LT((R * in_glass_hand.value() - pour.value()).norm(), 1e-14);
}

TEST(DocsTasksSnippets, Orientation) {
  const wbik::Model& model = ::model();
  const Eigen::VectorXd q = someConfiguration();
  // BEGIN SNIPPET orientation
  // The right hand's full orientation, relative to the upper body.
  wbik::OrientationTask hand(model, "r_hand", "upper_body");
  hand.setReference(Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY())));
  hand.resetCommand();

  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  Eigen::MatrixXd J(3, model.nv());
  hand.update(model, data, J);  // relative angular velocity rows, in upper_body coordinates
  Eigen::VectorXd e(3);
  hand.error(e);  // rotation vector of R_cmd R^T: exp([e]x) R = R_cmd
  // END SNIPPET orientation
  const Eigen::AngleAxisd step(e.norm(), e.normalized());
  EXPECT_LT((step.toRotationMatrix() * hand.value() - hand.command()).norm(), 1e-12);
}

TEST(DocsTasksSnippets, Joint) {
  const wbik::Model& model = ::model();
  const Eigen::VectorXd q = someConfiguration();
  // BEGIN SNIPPET joint
  // Hold the head still, or the whole body in a posture.
  wbik::JointTask head(model, {"head_pan", "head_tilt"});
  head.setReference(Eigen::Vector2d(0.0, 0.3));
  wbik::JointTask posture(model);  // every coordinate, in model.dofNames() order
  posture.setReference(model.zeroPoints());

  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  Eigen::MatrixXd J(head.dim(), model.nv());
  head.update(model, data, J);  // rows of the identity; value() = (q[head_pan], q[head_tilt])
  // END SNIPPET joint
  EXPECT_EQ(posture.dim(), model.nq());
  EXPECT_NEAR(head.value()[1], q[model.dofIndex("head_tilt")], 1e-15);
}

TEST(DocsTasksSnippets, CenterOfMass) {
  const wbik::Model& model = ::model();
  const Eigen::VectorXd q = someConfiguration();
  // BEGIN SNIPPET center_of_mass
  // Keep the centre of mass over a point of the ground plane: its horizontal part, 2 rows.
  wbik::CenterOfMassTask balance(model, wbik::Axes::horizontal());
  balance.setReference(Eigen::Vector2d(0.02, 0.0));

  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  Eigen::MatrixXd J(balance.dim(), model.nv());
  balance.update(model, data, J);
  const Eigen::Vector3d com = balance.centerOfMass();  // all three coordinates, world
  // END SNIPPET center_of_mass
  EXPECT_EQ(balance.value(), com.head<2>());
  EXPECT_GT(balance.totalMass(), 0.0);
}

TEST(DocsTasksSnippets, TaskSet) {
  const wbik::Model& model = ::model();
  const Eigen::VectorXd q = someConfiguration();
  // BEGIN SNIPPET task_set
  wbik::TaskSet tasks;
  auto& pour = tasks.add<wbik::RelativePositionTask>(model, "bottle_tip", "glass_orifice");
  auto& head = tasks.add<wbik::JointTask>(model, std::vector<std::string>{"head_pan", "head_tilt"});
  pour.setReference(Eigen::Vector3d(0.0, 0.0, 0.2));
  head.setReference(Eigen::Vector2d(0.0, 0.3));

  // Sized once for all tasks; each step fills the top activeDim() rows without allocating.
  Eigen::MatrixXd J(tasks.maxDim(), model.nv());
  Eigen::VectorXd e(tasks.maxDim());
  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  tasks.resetCommands();
  const int rows = tasks.update(model, data, J);  // 3 + 2
  tasks.error(e);

  head.setActive(false);  // at run time: the next update stacks only the 3 rows of `pour`
  // END SNIPPET task_set
  EXPECT_EQ(rows, 5);
  EXPECT_EQ(tasks.update(model, data, J), 3);
}

TEST(DocsTasksSnippets, Pose) {
  const wbik::Model& model = ::model();
  const Eigen::VectorXd q = someConfiguration();
  // BEGIN SNIPPET pose
  // The right hand's full pose in the world: 3 position rows, then 3 rotation rows.
  wbik::PoseTask hand(model, "r_hand");
  // The bottle tip's pose in the upper body, its rotation about its own z axis left free: 5 rows.
  wbik::PoseTask bottle(model, "bottle_tip", Eigen::Vector3d::Zero(), "upper_body", wbik::Axes(),
                        wbik::Axes{wbik::Axis::X, wbik::Axis::Y});

  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() = Eigen::Vector3d(0.35, -0.2, 0.9);
  target.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()).toRotationMatrix();
  hand.setReference(target);  // both parts; setReference(Vector3d) sets the position alone
  hand.resetCommand();

  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  Eigen::MatrixXd J(hand.dim(), model.nv());
  hand.update(model, data, J);
  Eigen::VectorXd e(hand.dim());
  hand.error(e);  // (p_cmd - p, log(R^T R_cmd)): the rotation part in r_hand's own axes
  // END SNIPPET pose
  EXPECT_EQ(bottle.dim(), 5);
  EXPECT_LT((e.head<3>() - (target.translation() - hand.position())).norm(), 1e-15);
  const Eigen::Matrix3d R = hand.rotation();
  const Eigen::AngleAxisd w(Eigen::Matrix3d(R.transpose() * target.linear()));
  EXPECT_LT((e.tail<3>() - w.angle() * w.axis()).norm(), 1e-12);
}

TEST(DocsTasksSnippets, LookAt) {
  const wbik::Model& model = ::model();
  const Eigen::VectorXd q = someConfiguration();
  // BEGIN SNIPPET look_at
  // The head camera's optical axis (its z axis) at the midpoint of both hands, and at a world
  // point 10 cm above the glass orifice.
  wbik::LookAtTask gaze(model, "head_camera", Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero(),
                        {{"l_hand_ref"}, {"r_hand_ref"}});
  wbik::LookAtTask above_glass(model, "head_camera", Eigen::Vector3d::UnitZ(),
                               Eigen::Vector3d::Zero(),
                               {{"glass_orifice", Eigen::Vector3d(0.0, 0.0, 0.1)}});
  gaze.resetCommand();  // the reference, a world offset from the targets' mean, is zero

  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  Eigen::MatrixXd J(2, model.nv());
  gaze.update(model, data, J);
  Eigen::VectorXd e(2);
  gaze.error(e);  // (0, angle between the optical axis and the line of sight)
  // END SNIPPET look_at
  EXPECT_EQ(e[1], gaze.angle());
  const Eigen::Vector3d mid =
      0.5 * (data.frame_pose[std::size_t(model.frameIndex("l_hand_ref"))].translation() +
             data.frame_pose[std::size_t(model.frameIndex("r_hand_ref"))].translation());
  EXPECT_LT((gaze.targetPosition() - mid).norm(), 1e-15);
  EXPECT_EQ(above_glass.dim(), 2);
}

TEST(DocsTasksSnippets, Levels) {
  const wbik::Model& model = ::model();
  // BEGIN SNIPPET levels
  wbik::TaskSet tasks;
  auto& pour = tasks.add<wbik::RelativePositionTask>(model, "bottle_tip", "glass_orifice");
  auto& glass = tasks.add<wbik::Attitude2DTask>(model, "glass_orifice");
  auto& head = tasks.add<wbik::JointTask>(model, std::vector<std::string>{"head_pan", "head_tilt"});
  glass.setLevel(1);              // the glass upright where the pouring leaves freedom
  head.setLevel(2).setGain(0.2);  // the head last, and slowly
  // END SNIPPET levels
  wbik::Data data(model);
  Eigen::VectorXd q = someConfiguration();
  wbik::forwardKinematics(model, data, q);
  const Eigen::Vector3d relative =
      data.frame_pose[std::size_t(model.frameIndex("bottle_tip"))].translation() -
      data.frame_pose[std::size_t(model.frameIndex("glass_orifice"))].translation();
  pour.setReference(relative + Eigen::Vector3d(0.001, 0.0, 0.0));
  head.setReference(Eigen::Vector2d(0.1, 0.2));
  wbik::Solver solver(model, tasks, nullptr);
  ASSERT_TRUE(solver.step(data, q, 0.01).ok());
  EXPECT_EQ(tasks.numLevels(), 3);
  EXPECT_EQ(tasks.rowOffset(2), 5);  // after the 3 + 2 rows of levels 0 and 1
  EXPECT_EQ(head.gain(), 0.2);
}

// ---- the document and this file must show the same code ----

TEST(DocsTasksSnippets, DocumentShowsExactlyTheCompiledCode) {
  const auto source = wbik_test::sourceSnippets(std::string(WBIK_SOURCE_DIR) +
                                                "/tests/test_docs_tasks_snippets.cpp");
  const auto document =
      wbik_test::documentSnippets(std::string(WBIK_SOURCE_DIR) + "/docs/tasks.md");
  ASSERT_EQ(source.size(), 9u);
  for (const auto& [name, code] : source) {
    const auto it = document.find(name);
    ASSERT_NE(it, document.end()) << "docs/tasks.md lacks snippet '" << name << "'";
    EXPECT_EQ(it->second, code) << "snippet '" << name << "' differs";
  }
  EXPECT_EQ(document.size(), source.size());
}

}  // namespace
