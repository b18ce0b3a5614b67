// The hard distance constraints: the damper's bound, the rows against central differences of the
// pair distances and against brute force for the pairs kept, and through the solver: a tip driven
// into an obstacle stops at the safety distance (and goes in without the constraint), an active
// row is met with the least-norm task solution beside it (checked against the closed form), far
// pairs change nothing, held-out motion is made up for, an obstacle faster than the limits still
// gives finite, reported steps, and no step allocates.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "support/allocation_counter.hpp"
#include "support/arm_collision.hpp"
#include "support/arm_model.hpp"
#include "wbik/collision/pair_search.hpp"
#include "wbik/collision_constraint.hpp"
#include "wbik/errors.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/random_configuration.hpp"
#include "wbik/solver.hpp"
#include "wbik/tasks/position_task.hpp"

namespace {

using wbik::CollisionConstraint;
using wbik::CollisionConstraintOptions;
using wbik::collision::CollisionModel;
using wbik::collision::Shape;

// With GJK tightened far below the finite differences' step.
double pairDistance(const CollisionModel& c, const wbik::Data& data, int pair) {
  wbik::collision::DistanceOptions tight;
  tight.gjk.tolerance = 1e-14;
  const auto& p = c.pairs()[static_cast<std::size_t>(pair)];
  const auto& a = c.shapes()[static_cast<std::size_t>(p.first)];
  const auto& b = c.shapes()[static_cast<std::size_t>(p.second)];
  return wbik::collision::distance(a.shape, wbik::collision::shapePose(a, data.frame_pose), b.shape,
                                   wbik::collision::shapePose(b, data.frame_pose), tight)
      .distance;
}

double closestDistance(const CollisionModel& c, const wbik::Data& data) {
  return wbik::collision::closestPair(c, data.frame_pose).result.distance;
}

TEST(CollisionConstraint, VelocityBoundIsTheDamperCappedAtOneStep) {
  CollisionConstraintOptions o;
  o.safety_distance = 0.02;
  o.influence_distance = 0.1;
  o.approach_speed = 0.4;  // rate 0.4 / 0.08 = 5 per second
  const double dt = 0.01;
  EXPECT_NEAR(CollisionConstraint::velocityBound(0.1, dt, o), -0.4, 1e-15);
  EXPECT_NEAR(CollisionConstraint::velocityBound(0.06, dt, o), -0.2, 1e-15);
  EXPECT_EQ(CollisionConstraint::velocityBound(0.02, dt, o), 0.0);
  EXPECT_NEAR(CollisionConstraint::velocityBound(-0.01, dt, o), 0.15, 1e-15);  // pushed apart
  // A rate above 1/dt would cross d_s within one step: it is capped there.
  EXPECT_NEAR(CollisionConstraint::velocityBound(0.06, 0.5, o), -0.04 / 0.5, 1e-15);
  // At the cap, one first-order step lands exactly on d_s.
  const double d = 0.07, big_dt = 0.3;
  EXPECT_NEAR(d + big_dt * CollisionConstraint::velocityBound(d, big_dt, o), 0.02, 1e-15);
}

TEST(CollisionConstraint, RowsAreTheDistanceDerivativesAndBounds) {
  const wbik::Model model = wbik_test::makeArm(6);
  CollisionConstraintOptions o;
  o.influence_distance = 0.3;
  o.max_pairs = 64;
  CollisionConstraint constraint(model, wbik_test::armCollision(model, 6), o);
  const CollisionModel& c = constraint.collisionModel();
  wbik::Data data(model), shifted(model);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int rows = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd q = wbik::randomConfiguration(model, rng);
    Eigen::VectorXd direction(model.nv());
    for (int i = 0; i < direction.size(); ++i)
      direction[i] = unit(rng);
    wbik::forwardKinematics(model, data, q);
    const int n = constraint.update(model, data, 0.01);
    for (int k = 0; k < n; ++k) {
      ++rows;
      const int pair = constraint.pair(k);
      EXPECT_NEAR(constraint.distance(k), pairDistance(c, data, pair),
                  1e-12 + constraint.result(k).error_bound);
      EXPECT_LT(constraint.distance(k), o.influence_distance);
      EXPECT_EQ(constraint.bound(k),
                CollisionConstraint::velocityBound(constraint.distance(k), 0.01, o));
      const double h = 1e-5;
      wbik::forwardKinematics(model, shifted, q + h * direction);
      const double plus = pairDistance(c, shifted, pair);
      wbik::forwardKinematics(model, shifted, q - h * direction);
      const double minus = pairDistance(c, shifted, pair);
      const double numeric = (plus - minus) / (2 * h);
      // Exact for sphere and capsule pairs; a box or a cylinder gives its closest points through
      // GJK, whose points are less accurate than its distance (found 6e-4 relative).
      const auto& shape_pair = c.pairs()[static_cast<std::size_t>(pair)];
      const bool swept = wbik::collision::detail::isSwept(
                             c.shapes()[static_cast<std::size_t>(shape_pair.first)].shape.type()) &&
                         wbik::collision::detail::isSwept(
                             c.shapes()[static_cast<std::size_t>(shape_pair.second)].shape.type());
      EXPECT_NEAR(constraint.gradient(k).dot(direction), numeric,
                  (swept ? 1e-6 : 2e-3) * (1.0 + std::abs(numeric)))
          << "pair " << pair << " at q " << q.transpose();
    }
    if (n > 0) {
      EXPECT_EQ(constraint.distance(constraint.closestRow()), closestDistance(c, data));
    }
  }
  EXPECT_GT(rows, 100);
}

TEST(CollisionConstraint, KeepsTheClosestPairsWhenMoreAreNear) {
  const wbik::Model model = wbik_test::makeArm(6);
  CollisionConstraintOptions o;
  o.influence_distance = 0.5;
  o.max_pairs = 3;
  CollisionConstraint constraint(model, wbik_test::armCollision(model, 6), o);
  wbik::Data data(model);
  std::mt19937 rng(5);
  int crowded = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = wbik::randomConfiguration(model, rng);
    wbik::forwardKinematics(model, data, q);
    std::vector<double> all;
    wbik::collision::forEachPairCloserThan(
        constraint.collisionModel(), data.frame_pose, o.influence_distance,
        [&](int, const wbik::collision::DistanceResult& r) { all.push_back(r.distance); },
        /*broad_phase=*/false);
    std::sort(all.begin(), all.end());
    const int n = constraint.update(model, data, 0.01);
    ASSERT_EQ(n, std::min<int>(3, static_cast<int>(all.size())));
    std::vector<double> kept;
    for (int k = 0; k < n; ++k)
      kept.push_back(constraint.distance(k));
    std::sort(kept.begin(), kept.end());
    for (int k = 0; k < n; ++k)
      EXPECT_NEAR(kept[static_cast<std::size_t>(k)], all[static_cast<std::size_t>(k)], 1e-12);
    crowded += all.size() > 3;
  }
  EXPECT_GT(crowded, 20);
}

TEST(CollisionConstraint, BadOptionsAndAnotherModelAreRefused) {
  const wbik::Model model = wbik_test::makeArm(6);
  const CollisionModel c = wbik_test::armCollision(model, 6);
  auto with = [&](auto change) {
    CollisionConstraintOptions o;
    change(o);
    return o;
  };
  EXPECT_THROW(CollisionConstraint(model, c, with([](auto& o) { o.safety_distance = -0.1; })),
               std::invalid_argument);
  EXPECT_THROW(CollisionConstraint(model, c, with([](auto& o) { o.influence_distance = 0.01; })),
               std::invalid_argument);
  EXPECT_THROW(CollisionConstraint(model, c, with([](auto& o) { o.approach_speed = 0.0; })),
               std::invalid_argument);
  EXPECT_THROW(CollisionConstraint(model, c, with([](auto& o) { o.max_pairs = 0; })),
               std::invalid_argument);
  const wbik::Model other = wbik_test::makeArm(4);
  EXPECT_THROW(CollisionConstraint(other, c), std::invalid_argument);
  // A constraint of another model (same shape of model, another instance) is refused by the
  // solver, which would read its rows with the wrong frames.
  const wbik::Model twin = wbik_test::makeArm(6);
  CollisionConstraint foreign(twin, wbik_test::armCollision(twin, 6));
  wbik::TaskSet tasks;
  tasks.add<wbik::PositionTask>(model, "tip");
  wbik::Solver solver(model, tasks, nullptr);
  EXPECT_THROW(solver.setCollisionConstraint(&foreign), wbik::ModelError);
  EXPECT_EQ(solver.collisionConstraint(), nullptr);
}

// The tip driven along a straight line through the ball obstacle.
struct ThroughTheBall {
  wbik::Model model = wbik_test::makeArm(6);
  CollisionModel shapes = wbik_test::armCollision(model, 6);
  Eigen::VectorXd start = Eigen::VectorXd::Zero(6);
  ThroughTheBall() { start << 0.1, 0.2, 0.0, 0.3, 0.0, 0.2; }

  struct Run {
    double closest = 1e9;  // over every pair and step
    int steps_with_active_rows = 0;
    double final_error = 0.0;
    bool all_ok = true;
  };

  Run run(CollisionConstraint* constraint, double dt = 0.01) const {
    wbik::TaskSet tasks;
    auto& tip = tasks.add<wbik::PositionTask>(model, "tip");
    const wbik::JointLimitCost limits(model);
    wbik::Solver solver(model, tasks, &limits);
    solver.setCollisionConstraint(constraint);
    wbik::Data data(model);
    Eigen::VectorXd q = start;
    wbik::forwardKinematics(model, data, q);
    const Eigen::Vector3d from = wbik::framePoint(data, model.frameIndex("tip"), {0, 0, 0});
    const Eigen::Vector3d ball(0.5, 0.3, 0.1);
    const Eigen::Vector3d to = ball + 1.5 * (ball - from);  // beyond the ball
    Run r;
    const int steps = static_cast<int>(3.0 / dt);
    for (int k = 1; k <= steps; ++k) {
      const double s = std::min(1.0, 1.5 * k / steps);
      tip.setReference(from + s * (to - from));
      const wbik::SolverStatus status = solver.step(data, q, dt);
      r.all_ok &= status.ok() && q.allFinite();
      r.steps_with_active_rows += status.distances.active > 0;
      wbik::forwardKinematics(model, data, q);
      r.closest = std::min(r.closest, closestDistance(shapes, data));
    }
    r.final_error = (wbik::framePoint(data, model.frameIndex("tip"), {0, 0, 0}) - to).norm();
    return r;
  }
};

TEST(CollisionConstraintSolver, ATipDrivenThroughAnObstacleStopsAtTheSafetyDistance) {
  const ThroughTheBall scene;
  wbik::Data data(scene.model);
  wbik::forwardKinematics(scene.model, data, scene.start);
  ASSERT_GT(closestDistance(scene.shapes, data), 0.09);  // clear of everything at the start
  const ThroughTheBall::Run free = scene.run(nullptr);
  EXPECT_TRUE(free.all_ok);
  EXPECT_LT(free.closest, -0.05);  // without the constraint the tip goes into the ball

  for (double dt : {0.01, 0.002}) {
    CollisionConstraintOptions o;
    o.safety_distance = 0.01;
    o.influence_distance = 0.05;
    CollisionConstraint constraint(scene.model, scene.shapes, o);
    const ThroughTheBall::Run held = scene.run(&constraint, dt);
    EXPECT_TRUE(held.all_ok);
    EXPECT_GT(held.steps_with_active_rows, 10);
    // The damper keeps d_s to first order; the curvature of the paths costs a little of it.
    EXPECT_GT(held.closest, 0.9 * o.safety_distance) << "dt " << dt;
    // The target is beyond the ball: the tip slides around it and arrives.
    EXPECT_LT(held.final_error, 1e-3);
  }
}

TEST(CollisionConstraintSolver, FarPairsChangeNothing) {
  const wbik::Model model = wbik_test::makeArm(6);
  CollisionModel far(model);
  far.addObstacle("far", Shape::sphere(0.1), Eigen::Isometry3d(Eigen::Translation3d(5, 5, 5)));
  far.addShape("tip_ball", "tip", Shape::sphere(0.05));
  CollisionConstraint constraint(model, far);
  const wbik::JointLimitCost limits(model);
  wbik::TaskSet tasks_a, tasks_b;
  auto& a = tasks_a.add<wbik::PositionTask>(model, "tip");
  auto& b = tasks_b.add<wbik::PositionTask>(model, "tip");
  wbik::Solver plain(model, tasks_a, &limits), constrained(model, tasks_b, &limits);
  constrained.setCollisionConstraint(&constraint);
  wbik::Data data_a(model), data_b(model);
  Eigen::VectorXd qa = Eigen::VectorXd::Constant(6, 0.3), qb = qa;
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector3d target(0.8 + 0.002 * k, 0.3, 0.2);
    a.setReference(target);
    b.setReference(target);
    ASSERT_TRUE(plain.step(data_a, qa, 0.01).ok());
    const wbik::SolverStatus status = constrained.step(data_b, qb, 0.01);
    ASSERT_TRUE(status.ok());
    EXPECT_EQ(status.distances.pairs, 0);
    EXPECT_EQ(status.distances.closest_pair, -1);
    ASSERT_EQ(qa, qb) << "step " << k;  // bit for bit
  }
  // Removing the constraint is allowed between steps.
  constrained.setCollisionConstraint(nullptr);
  EXPECT_TRUE(constrained.step(data_b, qb, 0.01).ok());
}

// One step in which a single pair is held: the row is met exactly and the task velocity is the
// least W-norm solution of [row; J] q_dot = [bound; x_dot], computed here in closed form.
TEST(CollisionConstraintSolver, AnActiveRowIsMetWithTheLeastNormTaskSolution) {
  const wbik::Model model = wbik_test::makeArm(6);
  CollisionModel c(model);
  const int ball =
      c.addObstacle("ball", Shape::sphere(0.1), Eigen::Isometry3d(Eigen::Translation3d(1, 1, 1)));
  c.addShape("tip_ball", "tip", Shape::sphere(0.04));
  CollisionConstraintOptions o;
  o.safety_distance = 0.02;
  o.influence_distance = 0.1;
  o.approach_speed = 0.2;
  CollisionConstraint constraint(model, c, o);
  wbik::TaskSet tasks;
  auto& tip = tasks.add<wbik::PositionTask>(model, "tip");
  wbik::SolverOptions options;
  options.null_space_step = 0.0;
  wbik::Solver solver(model, tasks, nullptr, options);
  solver.setCollisionConstraint(&constraint);
  wbik::Data data(model);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 200 && checked < 30; ++trial) {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i)
      q[i] = u(rng);
    wbik::forwardKinematics(model, data, q);
    const Eigen::Vector3d p = wbik::framePoint(data, model.frameIndex("tip"), {0, 0, 0});
    // The ball 0.07 m from the tip's surface, the target 5 mm beyond it, one step of 0.01 s: the
    // tip would approach at 0.5 m/s where 0.1 m/s is allowed.
    Eigen::Vector3d n(u(rng), u(rng), u(rng)), side(u(rng), u(rng), u(rng));
    n.normalize();
    side = (side - side.dot(n) * n).normalized();  // the part of the motion the ball allows
    constraint.setObstaclePose(ball, Eigen::Isometry3d(Eigen::Translation3d(p + 0.21 * n)));
    tip.setReference(p + 0.005 * n + 0.003 * side);
    const Eigen::VectorXd q0 = q;
    const wbik::SolverStatus status = solver.step(data, q, 0.01);
    ASSERT_TRUE(status.ok());
    if (status.distances.active != 1 || status.saturation.active() || status.damped) continue;
    ++checked;
    ASSERT_EQ(constraint.rows(), 1);
    EXPECT_NEAR(status.distances.closest_distance, 0.07, 1e-12);
    EXPECT_TRUE(status.distances.met);
    EXPECT_EQ(status.distances.scale, 1.0);
    const Eigen::VectorXd& qdot = solver.jointVelocity();
    // Met but for the constraint's own trace of regularisation (1e-12 against 1e-4).
    EXPECT_NEAR(constraint.gradient(0).dot(qdot), constraint.bound(0), 1e-7);
    Eigen::MatrixXd M(4, 6);
    M.row(0) = constraint.gradient(0).transpose();
    M.bottomRows(3) = solver.jacobian().topRows(3);
    Eigen::VectorXd r(4);
    r << constraint.bound(0), solver.taskError().head(3) / 0.01;
    // The constraint's row hard (1e-12), the task's damped with lambda^2 = max_damping.
    const Eigen::MatrixXd Winv = solver.inverseWeights().asDiagonal();
    Eigen::MatrixXd A = M * Winv * M.transpose();
    A.diagonal() += Eigen::Vector4d(1e-12, 1e-4, 1e-4, 1e-4);
    const Eigen::VectorXd expected = Winv * M.transpose() * A.ldlt().solve(r);
    EXPECT_LE((qdot - expected).norm(), 1e-8 * (1.0 + expected.norm()));
    EXPECT_LE((q - q0 - 0.01 * qdot).norm(), 1e-12);
    // The tip slides: the sideways part of the task is met but for the damping.
    const Eigen::Vector3d tip_velocity = solver.jacobian().topRows(3) * qdot;
    EXPECT_NEAR(tip_velocity.dot(side), 0.3, 1e-3);
  }
  EXPECT_GE(checked, 10);
}

TEST(CollisionConstraintSolver, HeldOutMotionTowardAnObstacleIsMadeUpFor) {
  const wbik::Model model = wbik_test::makeArm(6);
  CollisionModel c(model);
  c.addObstacle("ball", Shape::sphere(0.1), Eigen::Isometry3d(Eigen::Translation3d(1.6, 0.25, 0)));
  c.addShape("tip_ball", "tip", Shape::sphere(0.04));
  CollisionConstraintOptions o;
  o.influence_distance = 0.2;
  CollisionConstraint constraint(model, c, o);
  wbik::TaskSet tasks;
  auto& tip = tasks.add<wbik::PositionTask>(model, "tip", Eigen::Vector3d::Zero(), "",
                                            wbik::Axes::fromMask(wbik::Axes::kX | wbik::Axes::kZ));
  wbik::Solver solver(model, tasks, nullptr);
  solver.setHeldOut({"j0"});
  solver.setCollisionConstraint(&constraint);
  wbik::Data data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6), held = Eigen::VectorXd::Zero(6);
  held[0] = 0.5;  // turns the arm toward the ball: the tip would run into it
  wbik::forwardKinematics(model, data, q);
  const Eigen::Vector3d start = wbik::framePoint(data, model.frameIndex("tip"), {0, 0, 0});
  tip.setReference(Eigen::Vector2d(start.x(), start.z()));
  double closest = 1e9;
  int active = 0;
  for (int k = 0; k < 200; ++k) {
    const wbik::SolverStatus status = solver.step(data, q, 0.01, held);
    ASSERT_TRUE(status.ok());
    active += status.distances.active > 0;
    for (int r = 0; r < constraint.rows(); ++r)
      EXPECT_GE(constraint.gradient(r).dot(solver.jointVelocity()),
                constraint.bound(r) - 1e-6 * (1 + std::abs(constraint.bound(r))));
    EXPECT_EQ(solver.jointVelocity()[0], 0.5);
    wbik::forwardKinematics(model, data, q);
    closest = std::min(closest, closestDistance(c, data));
  }
  EXPECT_GT(active, 10);
  EXPECT_GT(closest, 0.9 * o.safety_distance);
}

// The tip holds its place while a ball moves onto the arm at 0.2 m/s: told the ball's velocity,
// the constraint keeps d_s; not told, the pair settles about v (d_i - d_s) / xi inside it.
TEST(CollisionConstraintSolver, AMovingObstacleIsKeptAwayWhenItsVelocityIsGiven) {
  const wbik::Model model = wbik_test::makeArm(6);
  CollisionModel c(model);
  for (int i = 0; i < 6; ++i)
    c.addShape("link_ball" + std::to_string(i), "link" + std::to_string(i), Shape::sphere(0.05),
               Eigen::Isometry3d(Eigen::Translation3d(0.125, 0, 0)));
  const int ball = c.addObstacle("ball", Shape::sphere(0.1), Eigen::Isometry3d::Identity());
  CollisionConstraintOptions o;
  o.safety_distance = 0.02;
  o.influence_distance = 0.1;
  o.approach_speed = 0.2;  // rate 2.5 per second: 0.2 m/s unknown costs 0.08 m
  auto run = [&](bool told) {
    CollisionConstraint constraint(model, c, o);
    wbik::TaskSet tasks;
    auto& tip = tasks.add<wbik::PositionTask>(model, "tip");
    wbik::Solver solver(model, tasks, nullptr);
    solver.setCollisionConstraint(&constraint);
    wbik::Data data(model);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
    q[1] = 0.3;
    wbik::forwardKinematics(model, data, q);
    tip.setReference(wbik::framePoint(data, model.frameIndex("tip"), {0, 0, 0}));
    // Down onto the middle of link 2 at 0.2 m/s.
    const Eigen::Vector3d target = wbik::framePoint(data, model.frameIndex("link2"), {0.125, 0, 0});
    const Eigen::Vector3d velocity(0, 0, -0.2);
    double least = 1e9;
    for (int k = 0; k < 300; ++k) {
      const Eigen::Vector3d at = target + Eigen::Vector3d(0, 0, 0.4) + 0.01 * k * velocity;
      EXPECT_TRUE(constraint.setObstaclePose(ball, Eigen::Isometry3d(Eigen::Translation3d(at))));
      if (told) {
        EXPECT_TRUE(constraint.setObstacleVelocity(ball, velocity));
      }
      EXPECT_TRUE(solver.step(data, q, 0.01).ok());
      for (int r = 0; r < constraint.rows(); ++r) {
        // The bound less the ball's closing rate n . v (the ball is the pair's second shape).
        const double closing = told ? constraint.result(r).normal.dot(velocity) : 0.0;
        EXPECT_NEAR(constraint.bound(r),
                    CollisionConstraint::velocityBound(constraint.distance(r), 0.01, o) - closing,
                    1e-15);
      }
      wbik::forwardKinematics(model, data, q);
      CollisionModel moved = c;
      moved.setObstaclePose(ball, Eigen::Isometry3d(Eigen::Translation3d(at + 0.01 * velocity)));
      least = std::min(least, closestDistance(moved, data));
    }
    return least;
  };
  EXPECT_LT(run(false), 0.5 * o.safety_distance);
  EXPECT_GT(run(true), 0.9 * o.safety_distance);
  CollisionConstraint constraint(model, c, o);
  EXPECT_FALSE(constraint.setObstacleVelocity(0, Eigen::Vector3d::UnitX()));  // a robot shape
  EXPECT_FALSE(constraint.setObstacleVelocity(ball, Eigen::Vector3d(NAN, 0, 0)));
}

TEST(CollisionConstraintSolver, AnObstacleFasterThanTheLimitsGivesFiniteReportedSteps) {
  const wbik::Model model = wbik_test::makeArm(6);
  CollisionModel c = wbik_test::armCollision(model, 6);
  const int ball = c.shapeIndex("ball");
  CollisionConstraint constraint(model, c);
  wbik::TaskSet tasks;
  auto& tip = tasks.add<wbik::PositionTask>(model, "tip");
  const wbik::JointLimitCost limits(model);
  wbik::Solver solver(model, tasks, &limits);
  solver.setCollisionConstraint(&constraint);
  wbik::Data data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(6, 0.2);
  wbik::forwardKinematics(model, data, q);
  tip.setReference(wbik::framePoint(data, model.frameIndex("tip"), {0, 0, 0}));
  int unmet = 0;
  for (int k = 0; k < 300; ++k) {
    // The ball sweeps across the first link at 10 m/s: 0.125 m from the base, 3 rad/s joints
    // move it at 0.4 m/s at most.
    const double y = -1.5 + 0.1 * (k % 30);
    constraint.setObstaclePose(ball, Eigen::Isometry3d(Eigen::Translation3d(0.15, y, 0.0)));
    const wbik::SolverStatus status = solver.step(data, q, 0.01);
    ASSERT_TRUE(status.ok());
    ASSERT_TRUE(q.allFinite());
    ASSERT_TRUE(std::isfinite(status.distances.scale));
    unmet += !status.distances.met;
    for (int i = 0; i < 6; ++i)
      EXPECT_LE(std::abs(solver.jointVelocity()[i]), 3.0 + 1e-12);
  }
  EXPECT_GT(unmet, 0);  // reported, not hidden
}

TEST(CollisionConstraintSolver, StepsWithActiveRowsDoNotAllocate) {
  const ThroughTheBall scene;
  CollisionConstraint constraint(scene.model, scene.shapes);
  wbik::TaskSet tasks;
  auto& tip = tasks.add<wbik::PositionTask>(scene.model, "tip");
  const wbik::JointLimitCost limits(scene.model);
  wbik::Solver solver(scene.model, tasks, &limits);
  solver.setCollisionConstraint(&constraint);
  wbik::Data data(scene.model);
  Eigen::VectorXd q = scene.start;
  int active = 0;
  wbik_test::AllocationScope scope;
  for (int k = 0; k < 300; ++k) {
    tip.setReference(Eigen::Vector3d(0.5, 0.3, 0.1));  // the ball's centre
    const wbik::SolverStatus status = solver.step(data, q, 0.01);
    EXPECT_TRUE(status.ok());
    active += status.distances.active;
  }
  EXPECT_EQ(scope.count(), 0);
  EXPECT_GT(active, 10);
}

}  // namespace
