// Priority levels (Task::setLevel): the joint velocity against the damped projected pseudo-inverse
// of Siciliano & Slotine written out densely here; level 0 met exactly while a lower level
// conflicts with it, on asimo21 and on real robots from shared/urdf (skipped without them); a
// lower level's conflicting tasks settling at their weighted compromise in the freedom left; a
// lower level reaching its target where nothing conflicts; one level bit for bit the default;
// bad levels refused naming the task; no allocation.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <string>

#include "support/allocation_counter.hpp"
#include "support/arm_model.hpp"
#include "wbik/collision/pair_search.hpp"
#include "wbik/collision_constraint.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/random_configuration.hpp"
#include "wbik/solver.hpp"
#include "wbik/tasks/orientation_task.hpp"
#include "wbik/tasks/position_task.hpp"
#include "wbik/urdf.hpp"

namespace {

Eigen::Vector3d framePoint(const wbik::Model& model, const wbik::Data& data, const char* frame) {
  return wbik::framePoint(data, model.frameIndex(frame), Eigen::Vector3d::Zero());
}

// The W^-1-weighted projector onto the null space of J0 and the damped projected pseudo-inverse:
// qdot = J0# x0 + P0 W^-1 J1^T (J1 P0 W^-1 J1^T + R1)^-1 (x1 - J1 J0# x0), R1 the lower level's
// diagonal (lambda^2 and the trace of it the solver keeps), written out with dense matrices.
Eigen::VectorXd prioritized(const Eigen::MatrixXd& J0, const Eigen::VectorXd& x0,
                            const Eigen::MatrixXd& J1, const Eigen::VectorXd& x1,
                            const Eigen::VectorXd& inverse_weights, const Eigen::VectorXd& R1) {
  const Eigen::MatrixXd Winv = inverse_weights.asDiagonal();
  const Eigen::MatrixXd A0 = J0 * Winv * J0.transpose();
  const Eigen::MatrixXd pinv0 = Winv * J0.transpose() * A0.inverse();
  const Eigen::MatrixXd P0 = Eigen::MatrixXd::Identity(J0.cols(), J0.cols()) - pinv0 * J0;
  const Eigen::VectorXd q0 = pinv0 * x0;
  Eigen::MatrixXd A1 = J1 * P0 * Winv * J1.transpose();
  A1.diagonal() += R1;
  return q0 + P0 * Winv * J1.transpose() * A1.inverse() * (x1 - J1 * q0);
}

// asimo21 (or a robot of shared/urdf): level 0 the left hand's position, level 1 the same hand
// pulled elsewhere (a conflict with level 0) and the right hand's position.
struct TwoLevels {
  wbik::Model model;
  wbik::TaskSet tasks;
  wbik::PositionTask *left, *pull, *right;
  TwoLevels(wbik::Model m, const char* l, const char* r) : model(std::move(m)) {
    left = &tasks.add<wbik::PositionTask>(model, l);
    pull = &tasks.add<wbik::PositionTask>(model, l);
    right = &tasks.add<wbik::PositionTask>(model, r);
    pull->setLevel(1);
    right->setLevel(1);
  }
};

void checkAgainstTheDenseForm(const wbik::Model& model, const char* l, const char* r) {
  TwoLevels s(model, l, r);
  wbik::SolverOptions options;
  options.null_space_step = 0.0;
  wbik::Solver solver(s.model, s.tasks, nullptr, options);
  wbik::Data data(s.model);
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 200 && checked < 20; ++trial) {
    Eigen::VectorXd q = wbik::randomConfiguration(s.model, rng, 0.2);
    wbik::forwardKinematics(s.model, data, q);
    const Eigen::Vector3d left = framePoint(s.model, data, l), right = framePoint(s.model, data, r);
    Eigen::Matrix3d nudges;
    for (int i = 0; i < 9; ++i)
      nudges.data()[i] = 1e-4 * n(rng);
    s.left->setReference(left + nudges.col(0));
    s.pull->setReference(left + nudges.col(1));
    s.right->setReference(right + nudges.col(2));
    const wbik::SolverStatus status = solver.step(data, q, 0.01);
    ASSERT_TRUE(status.ok());
    if (status.damped || status.saturation.count > 0) continue;
    ++checked;
    // Rows: level 0 first (the left hand), then level 1 (the pull, the right hand).
    EXPECT_EQ(s.tasks.rowOffset(0), 0);
    EXPECT_EQ(s.tasks.rowOffset(1), 3);
    EXPECT_EQ(s.tasks.rowOffset(2), 6);
    ASSERT_EQ(s.tasks.numLevels(), 2);
    const Eigen::MatrixXd J = solver.jacobian().topRows(9);
    const Eigen::VectorXd x = solver.taskError().head(9) / 0.01;
    const Eigen::VectorXd R1 = Eigen::VectorXd::Constant(6, 1e-4 * (1.0 + 1e-8));
    const Eigen::VectorXd expected = prioritized(J.topRows(3), x.head(3), J.bottomRows(6),
                                                 x.tail(6), solver.inverseWeights(), R1);
    const Eigen::VectorXd& qdot = solver.jointVelocity();
    EXPECT_LE((qdot - expected).norm(), 1e-8 * (1.0 + expected.norm())) << l;
    // Level 0 exactly as if alone: its rows get their velocity whatever level 1 asks.
    EXPECT_LE((J.topRows(3) * qdot - x.head(3)).norm(), 1e-9 * (1.0 + x.head(3).norm()));
    EXPECT_EQ(status.saturation.task_scales[0], 1.0);
  }
  EXPECT_GE(checked, 10) << l;
}

TEST(PriorityLevels, TheVelocityIsTheDampedProjectedPseudoInverse) {
  checkAgainstTheDenseForm(wbik::loadUrdfFile(std::string(WBIK_MODELS_DIR) + "/asimo21.urdf"),
                           "l_hand_ref", "r_hand_ref");
  struct Robot {
    const char *file, *left, *right;
  };
  for (const Robot& r :
       {Robot{"talos_full_v2.urdf", "gripper_left_base_link", "gripper_right_base_link"},
        Robot{"unitree_h1.urdf", "left_elbow_link", "right_elbow_link"}}) {
    const std::string path = std::string(WBIK_SHARED_URDF_DIR) + "/" + r.file;
    if (!std::ifstream(path)) continue;
    checkAgainstTheDenseForm(wbik::loadUrdfFile(path), r.left, r.right);
  }
}

// Closed loop on asimo21: level 0 holds the left hand while level 1 pulls it 5 cm away and moves
// the right hand: the left hand stays where level 0 wants it, the right hand arrives.
TEST(PriorityLevels, ALowerLevelNeverDisturbsAHigherOneAndUsesTheFreedomLeft) {
  TwoLevels s(wbik::loadUrdfFile(std::string(WBIK_MODELS_DIR) + "/asimo21.urdf"), "l_hand_ref",
              "r_hand_ref");
  const wbik::JointLimitCost limits(s.model);
  wbik::Solver solver(s.model, s.tasks, &limits);
  wbik::Data data(s.model);
  Eigen::VectorXd q = s.model.zeroPoints();
  q[s.model.dofIndex("l_elbow")] = q[s.model.dofIndex("r_elbow")] = -1.2;
  wbik::forwardKinematics(s.model, data, q);
  const Eigen::Vector3d hold = framePoint(s.model, data, "l_hand_ref");
  const Eigen::Vector3d start = framePoint(s.model, data, "r_hand_ref");
  const Eigen::Vector3d right = start + Eigen::Vector3d(0.05, -0.03, 0.04);
  s.left->setReference(hold);
  s.pull->setReference(hold + Eigen::Vector3d(0.05, 0.0, 0.0));
  double worst = 0.0;
  for (int k = 0; k < 400; ++k) {
    s.right->setReference(start + std::min(1.0, k / 200.0) * (right - start));  // 0.4 mm a step
    ASSERT_TRUE(solver.step(data, q, 0.01).ok());
    wbik::forwardKinematics(s.model, data, q);
    worst = std::max(worst, (framePoint(s.model, data, "l_hand_ref") - hold).norm());
  }
  // Level 0 is met to first order in every step: what is left is the step's second order.
  EXPECT_LT(worst, 1e-5);
  EXPECT_LT((framePoint(s.model, data, "l_hand_ref") - hold).norm(), 1e-9);
  EXPECT_LT((framePoint(s.model, data, "r_hand_ref") - right).norm(), 1e-6);

  // The same stack on one level: the pull drags the left hand to the middle.
  TwoLevels flat(s.model, "l_hand_ref", "r_hand_ref");
  flat.pull->setLevel(0);
  flat.right->setLevel(0);
  flat.left->setReference(hold);
  flat.pull->setReference(hold + Eigen::Vector3d(0.05, 0.0, 0.0));
  wbik::Solver one(flat.model, flat.tasks, &limits);
  Eigen::VectorXd p = s.model.zeroPoints();
  p[s.model.dofIndex("l_elbow")] = p[s.model.dofIndex("r_elbow")] = -1.2;
  for (int k = 0; k < 400; ++k) {
    flat.right->setReference(start + std::min(1.0, k / 200.0) * (right - start));
    ASSERT_TRUE(one.step(data, p, 0.01).ok());
  }
  wbik::forwardKinematics(s.model, data, p);
  EXPECT_GT((framePoint(s.model, data, "l_hand_ref") - hold).norm(), 0.02);
}

// Two position tasks on the tip of a 9-DoF arm, both at level 1 beneath a level-0 task on the
// arm's middle: they settle at their weighted mean, the middle stays put.
TEST(PriorityLevels, ConflictingTasksOfALowerLevelSettleAtTheirWeightedCompromise) {
  for (const auto& [w_a, w_b] : {std::pair{1.0, 1.0}, {1.0, 4.0}, {9.0, 1.0}}) {
    const wbik::Model model = wbik_test::makeArm(9);
    wbik::TaskSet tasks;
    auto& middle = tasks.add<wbik::PositionTask>(model, "link3");
    auto& a = tasks.add<wbik::PositionTask>(model, "tip");
    auto& b = tasks.add<wbik::PositionTask>(model, "tip");
    EXPECT_EQ(&a.setLevel(1), &a);
    b.setLevel(1).setWeight(w_b);
    a.setWeight(w_a);
    wbik::Solver solver(model, tasks, nullptr);
    wbik::Data data(model);
    Eigen::VectorXd q = Eigen::VectorXd::Constant(9, 0.3);
    wbik::forwardKinematics(model, data, q);
    const Eigen::Vector3d hold = framePoint(model, data, "link3");
    const Eigen::Vector3d tip = framePoint(model, data, "tip");
    const Eigen::Vector3d ta = tip + Eigen::Vector3d(0.06, -0.02, 0.03);
    const Eigen::Vector3d tb = tip + Eigen::Vector3d(-0.03, 0.05, -0.04);
    middle.setReference(hold);
    a.setReference(ta);
    b.setReference(tb);
    for (int k = 0; k < 3000; ++k)
      ASSERT_TRUE(solver.step(data, q, 0.01).ok());
    wbik::forwardKinematics(model, data, q);
    const Eigen::Vector3d expected = (w_a * ta + w_b * tb) / (w_a + w_b);
    EXPECT_LT((framePoint(model, data, "tip") - expected).norm(), 1e-6) << w_a << " " << w_b;
    EXPECT_LT((framePoint(model, data, "link3") - hold).norm(), 1e-9);
  }
}

// Level 0 holds the middle of an arm; level 1 pulls the middle elsewhere and drives the tip into
// a ball that the distance constraints keep away: the middle stays, the tip stops at d_s.
TEST(PriorityLevels, LevelsHoldBeneathTheDistanceConstraints) {
  const wbik::Model model = wbik_test::makeArm(6);
  wbik::collision::CollisionModel shapes(model);
  shapes.addShape("tip_ball", "tip", wbik::collision::Shape::sphere(0.04));
  wbik::Data data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(6, 0.3);
  wbik::forwardKinematics(model, data, q);
  // A point of link 4 off its axis: four joints move it, level 0 is regular.
  const Eigen::Vector3d point(0.1, 0.05, 0.0);
  const Eigen::Vector3d hold = wbik::framePoint(data, model.frameIndex("link4"), point);
  const Eigen::Vector3d tip = framePoint(model, data, "tip");
  const Eigen::Vector3d ball = tip + Eigen::Vector3d(0.0, 0.0, 0.25);
  shapes.addObstacle("ball", wbik::collision::Shape::sphere(0.1),
                     Eigen::Isometry3d(Eigen::Translation3d(ball)));
  wbik::CollisionConstraintOptions o;
  o.safety_distance = 0.02;
  o.influence_distance = 0.08;
  wbik::CollisionConstraint constraint(model, shapes, o);
  wbik::TaskSet tasks;
  auto& middle = tasks.add<wbik::PositionTask>(model, "link4", point);
  auto& pull = tasks.add<wbik::PositionTask>(model, "link4", point);
  auto& reach = tasks.add<wbik::PositionTask>(model, "tip");
  pull.setLevel(1);
  reach.setLevel(1);
  middle.setReference(hold);
  pull.setReference(hold + Eigen::Vector3d(0.0, 0.05, 0.0));
  wbik::Solver solver(model, tasks, nullptr);
  solver.setCollisionConstraint(&constraint);
  double worst = 0.0, closest = 1e9;
  int held = 0;
  for (int k = 0; k < 300; ++k) {
    reach.setReference(tip + std::min(1.0, k / 150.0) * (ball - tip));  // into the ball's centre
    const wbik::SolverStatus status = solver.step(data, q, 0.01);
    ASSERT_TRUE(status.ok());
    held += status.distances.active > 0;
    wbik::forwardKinematics(model, data, q);
    worst =
        std::max(worst, (wbik::framePoint(data, model.frameIndex("link4"), point) - hold).norm());
    closest =
        std::min(closest, wbik::collision::closestPair(shapes, data.frame_pose).result.distance);
  }
  EXPECT_GT(held, 20);
  EXPECT_GT(closest, 0.9 * o.safety_distance);
  EXPECT_LT(worst, 1e-4);  // the second order of the steps; the pull alone would move it 5 cm
}

TEST(PriorityLevels, OneLevelIsTheDefaultBitForBitAndBadLevelsAreRefused) {
  const wbik::Model model = wbik_test::makeArm(6);
  wbik::TaskSet a, b;
  a.add<wbik::PositionTask>(model, "tip").setReference(Eigen::Vector3d(0.8, 0.3, 0.2));
  auto& t = b.add<wbik::PositionTask>(model, "tip");
  t.setReference(Eigen::Vector3d(0.8, 0.3, 0.2));
  t.setLevel(3).setLevel(0);
  wbik::Solver sa(model, a, nullptr), sb(model, b, nullptr);
  wbik::Data da(model), db(model);
  Eigen::VectorXd qa = Eigen::VectorXd::Constant(6, 0.3), qb = qa;
  for (int k = 0; k < 50; ++k) {
    ASSERT_TRUE(sa.step(da, qa, 0.01).ok());
    ASSERT_TRUE(sb.step(db, qb, 0.01).ok());
    ASSERT_EQ(qa, qb);
  }
  // A single task at level 2: one level, solved as level 0 is.
  t.setLevel(2);
  ASSERT_TRUE(sb.step(db, qb, 0.01).ok());
  EXPECT_EQ(b.numLevels(), 1);
  for (int bad : {-1, wbik::Task::kMaxLevel + 1}) {
    try {
      t.setLevel(bad);
      FAIL();
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(t.name()), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(t.level(), 2);
}

TEST(PriorityLevels, StepsWithThreeLevelsDoNotAllocate) {
  const wbik::Model model = wbik::loadUrdfFile(std::string(WBIK_MODELS_DIR) + "/asimo21.urdf");
  wbik::TaskSet tasks;
  auto& left = tasks.add<wbik::PositionTask>(model, "l_hand_ref");
  auto& right = tasks.add<wbik::PositionTask>(model, "r_hand_ref");
  auto& turn = tasks.add<wbik::OrientationTask>(model, "l_hand_ref");
  right.setLevel(1);
  turn.setLevel(2);
  const wbik::JointLimitCost limits(model);
  wbik::Solver solver(model, tasks, &limits);
  wbik::Data data(model);
  Eigen::VectorXd q = model.zeroPoints();
  wbik::forwardKinematics(model, data, q);
  const Eigen::Vector3d l = framePoint(model, data, "l_hand_ref");
  const Eigen::Vector3d r = framePoint(model, data, "r_hand_ref");
  wbik_test::AllocationScope scope;
  for (int k = 0; k < 200; ++k) {
    left.setReference(l + Eigen::Vector3d(0.002 * k, 0, 0));
    right.setReference(r + Eigen::Vector3d(0, 0.002 * k, 0));
    const wbik::SolverStatus status = solver.step(data, q, 0.01);
    EXPECT_TRUE(status.ok());
  }
  EXPECT_EQ(scope.count(), 0);
  EXPECT_EQ(tasks.numLevels(), 3);
}

}  // namespace
