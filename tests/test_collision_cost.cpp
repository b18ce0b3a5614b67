// The collision model (pairs, exclusions, loading), the broad phase against brute force, the
// collision cost's gradient against central differences, the weighted sum of costs, no
// allocation, and the cost keeping an arm away from an obstacle through the solver's null space.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <set>

#include "support/allocation_counter.hpp"
#include "support/arm_collision.hpp"
#include "support/arm_model.hpp"
#include "wbik/collision/collision_loading.hpp"
#include "wbik/collision_cost.hpp"
#include "wbik/errors.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/random_configuration.hpp"
#include "wbik/solver.hpp"
#include "wbik/tasks/position_task.hpp"
#include "wbik/urdf.hpp"
#include "wbik/weighted_cost_sum.hpp"

namespace {

using wbik::collision::CollisionModel;
using wbik::collision::Shape;

using wbik_test::armCollision;

TEST(CollisionModel, PairsLeaveOutAdjacentLinksAndExclusions) {
  const wbik::Model model = wbik_test::makeArm(6);
  CollisionModel c = armCollision(model, 6);
  // Robot groups: link0..link5 and tip (rigid with link5); obstacles: ball, table.
  std::set<std::pair<std::string, std::string>> pairs;
  for (const auto& p : c.pairs())
    pairs.insert({c.shapes()[static_cast<std::size_t>(p.first)].name,
                  c.shapes()[static_cast<std::size_t>(p.second)].name});
  EXPECT_FALSE(pairs.count({"capsule0", "capsule1"}));  // adjacent
  EXPECT_TRUE(pairs.count({"capsule0", "capsule2"}));
  EXPECT_FALSE(pairs.count({"capsule5", "tip_box"}));  // the same rigid body
  EXPECT_FALSE(pairs.count({"capsule4", "tip_box"}));  // tip is rigid with link5, adjacent to link4
  EXPECT_TRUE(pairs.count({"capsule3", "tip_box"}));
  EXPECT_FALSE(pairs.count({"tip_box", "tip_cylinder"}));  // same frame
  EXPECT_TRUE(pairs.count({"capsule0", "ball"}));
  EXPECT_FALSE(pairs.count({"ball", "table"}));  // obstacle against obstacle
  // Robot-robot: 6 capsules with 5 adjacent pairs -> 15 - 5 = 10, tip shapes against link0..link3
  // -> 8; robot-obstacle: 8 robot shapes x 2.
  EXPECT_EQ(c.pairs().size(), 10u + 8u + 16u);
  c.excludeFramePair("link0", "link2");
  EXPECT_EQ(c.pairs().size(), 33u);
  c.excludeShapePair("tip_box", "ball");
  EXPECT_EQ(c.pairs().size(), 32u);
  EXPECT_THROW(c.excludeFramePair("link0", "lnk2"), wbik::ModelError);
  try {
    c.addShape("x", "lnk3", Shape::sphere(0.1));
    FAIL();
  } catch (const wbik::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("link3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(c.addShape("capsule0", "link3", Shape::sphere(0.1)), wbik::ModelError);
}

TEST(CollisionModel, BroadPhaseGivesTheBruteForceResult) {
  const wbik::Model model = wbik_test::makeArm(6);
  const CollisionModel c = armCollision(model, 6);
  wbik::Data data(model);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-2.0, 2.5);
  int skipped = 0, close = 0;
  for (int k = 0; k < 300; ++k) {
    Eigen::VectorXd q(model.nv());
    for (int i = 0; i < q.size(); ++i)
      q[i] = u(rng);
    wbik::forwardKinematics(model, data, q);
    for (double cutoff : {0.0, 0.05, 0.2}) {
      std::vector<std::pair<int, double>> fast, brute;
      const int checked = wbik::collision::forEachPairCloserThan(
          c, data.frame_pose, cutoff,
          [&](int p, const auto& r) { fast.emplace_back(p, r.distance); });
      const int all = wbik::collision::forEachPairCloserThan(
          c, data.frame_pose, cutoff,
          [&](int p, const auto& r) { brute.emplace_back(p, r.distance); }, false);
      ASSERT_EQ(fast, brute);
      EXPECT_EQ(all, static_cast<int>(c.pairs().size()));
      skipped += all - checked;
      close += static_cast<int>(fast.size());
    }
    const auto a = wbik::collision::closestPair(c, data.frame_pose);
    const auto b = wbik::collision::closestPair(c, data.frame_pose, false);
    EXPECT_EQ(a.pair, b.pair);
    EXPECT_EQ(a.result.distance, b.result.distance);
  }
  EXPECT_GT(skipped, 0);
  EXPECT_GT(close, 0);
}

// Central differences of the value through forward kinematics.
Eigen::VectorXd numericGradient(const wbik::Model& model, const wbik::Cost& cost,
                                const Eigen::VectorXd& q, double h = 1e-6) {
  wbik::Data data(model);
  Eigen::VectorXd g(q.size());
  for (int i = 0; i < q.size(); ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    wbik::forwardKinematics(model, data, qp);
    const double hp = cost.value(model, data, qp);
    wbik::forwardKinematics(model, data, qm);
    const double hm = cost.value(model, data, qm);
    g[i] = (hp - hm) / (2.0 * h);
  }
  return g;
}

TEST(CollisionCost, GradientMatchesCentralDifferences) {
  const wbik::Model model = wbik_test::makeArm(6);
  const wbik::CollisionCost cost(model, armCollision(model, 6), 0.15, 2.0);
  wbik::Data data(model);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-2.0, 2.5);
  int active = 0;
  for (int k = 0; k < 200; ++k) {
    Eigen::VectorXd q(model.nv());
    for (int i = 0; i < q.size(); ++i)
      q[i] = u(rng);
    wbik::forwardKinematics(model, data, q);
    const double h = cost.value(model, data, q);
    Eigen::VectorXd g(model.nv());
    cost.gradient(model, data, q, g);
    if (h == 0.0) {
      EXPECT_EQ(g.norm(), 0.0);
      continue;
    }
    ++active;
    const Eigen::VectorXd numeric = numericGradient(model, cost, q);
    // Box and cylinder contacts switch features at isolated configurations; away from those the
    // gradient is exact to the differences' error.
    EXPECT_LE((g - numeric).norm(), 1e-5 * (1.0 + numeric.norm())) << "q " << q.transpose() << "\n"
                                                                   << g.transpose() << "\n"
                                                                   << numeric.transpose();
  }
  EXPECT_GT(active, 40);
}

TEST(CollisionCost, ValueIsTheSumOverClosePairs) {
  const wbik::Model model = wbik_test::makeArm(4);
  CollisionModel c(model);
  c.addObstacle("ball", Shape::sphere(0.1), Eigen::Isometry3d(Eigen::Translation3d(0.3, 0.0, 0.0)));
  c.addShape("s", "link1", Shape::sphere(0.05));  // link1's origin is at (0.25, 0, 0) at q = 0
  const wbik::CollisionCost cost(model, c, 0.2, 3.0);
  wbik::Data data(model);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nv());
  wbik::forwardKinematics(model, data, q);
  // Overlap: d = 0.05 - 0.15 = -0.1 -> 1/2 * 3 * ((0.2 + 0.1) / 0.2)^2.
  EXPECT_NEAR(cost.value(model, data, q), 0.5 * 3.0 * 1.5 * 1.5, 1e-12);
  EXPECT_THROW(wbik::CollisionCost(model, c, 0.0), std::invalid_argument);
  EXPECT_THROW(wbik::CollisionCost(model, c, 0.1, -1.0), std::invalid_argument);
  std::vector<int> frames;
  EXPECT_TRUE(cost.framesRead(frames));
  EXPECT_EQ(frames, std::vector<int>{model.frameIndex("link1")});
}

TEST(WeightedCostSum, IsTheWeightedSumWithItsGradient) {
  const wbik::Model model = wbik_test::makeArm(6);
  const wbik::CollisionCost collision(model, armCollision(model, 6), 0.15);
  const wbik::JointLimitCost limits(model);
  wbik::WeightedCostSum sum(model);
  sum.add(limits, 0.5).add(collision, 4.0);
  wbik::Data data(model);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-2.0, 2.5);
  for (int k = 0; k < 30; ++k) {
    Eigen::VectorXd q(model.nv());
    for (int i = 0; i < q.size(); ++i)
      q[i] = u(rng);
    wbik::forwardKinematics(model, data, q);
    EXPECT_NEAR(sum.value(model, data, q),
                0.5 * limits.value(q) + 4.0 * collision.value(model, data, q), 1e-12);
    Eigen::VectorXd g(model.nv()), gl(model.nv()), gc(model.nv());
    sum.gradient(model, data, q, g);
    limits.gradient(q, gl);
    collision.gradient(model, data, q, gc);
    EXPECT_LE((g - 0.5 * gl - 4.0 * gc).norm(), 1e-12);
    EXPECT_LE((g - numericGradient(model, sum, q)).norm(), 1e-5 * (1.0 + g.norm()));
  }
  std::vector<int> frames;
  EXPECT_TRUE(sum.framesRead(frames));
  EXPECT_EQ(frames, collision.collisionModel().framesWithShapes());
  EXPECT_THROW(sum.add(limits, -1.0), std::invalid_argument);
  // A term of another model (same structure, another Model object) is refused by name.
  const wbik::Model other = wbik_test::makeArm(6);
  const wbik::JointLimitCost other_limits(other);
  EXPECT_THROW(sum.add(other_limits), wbik::ModelError);
  EXPECT_EQ(sum.size(), 2u);
}

TEST(CollisionCost, ValueGradientAndMovingObstaclesDoNotAllocate) {
  const wbik::Model model = wbik_test::makeArm(6);
  wbik::CollisionCost cost(model, armCollision(model, 6), 0.15);
  const int ball = cost.collisionModel().shapeIndex("ball");
  wbik::Data data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(model.nv(), 0.7), g(model.nv());
  double total = 0.0;
  wbik_test::AllocationScope scope;
  for (int k = 0; k < 50; ++k) {
    q[1] = -1.5 + 0.06 * k;
    ASSERT_TRUE(cost.setObstaclePose(
        ball, Eigen::Isometry3d(Eigen::Translation3d(0.3 + 0.004 * k, 0.2, 0.0))));
    wbik::forwardKinematics(model, data, q);
    total += cost.value(model, data, q);
    cost.gradient(model, data, q, g);
    total += g.sum();
  }
  EXPECT_EQ(scope.count(), 0);
  EXPECT_TRUE(std::isfinite(total));
  // Not an obstacle, out of range, or not finite: refused, nothing moves.
  const Eigen::Isometry3d before =
      cost.collisionModel().shapes()[static_cast<std::size_t>(ball)].placement;
  EXPECT_FALSE(cost.setObstaclePose(0, Eigen::Isometry3d::Identity()));
  EXPECT_FALSE(cost.setObstaclePose(1000, Eigen::Isometry3d::Identity()));
  EXPECT_FALSE(
      cost.setObstaclePose(ball, Eigen::Isometry3d(Eigen::Translation3d(std::nan(""), 0.0, 0.0))));
  EXPECT_TRUE(
      cost.collisionModel().shapes()[static_cast<std::size_t>(ball)].placement.isApprox(before));
  EXPECT_TRUE(cost.collisionModel().shapes()[0].placement.isApprox(
      armCollision(model, 6).shapes()[0].placement));
}

// A position task holds the tip while the elbow would pass through a ball: in the null space the
// collision cost keeps the arm out of it, without the cost it goes in.
TEST(CollisionCost, KeepsTheArmOutOfAnObstacleThroughTheNullSpace) {
  const wbik::Model model = wbik_test::makeArm(6);
  CollisionModel c = armCollision(model, 6);
  wbik::Data data(model);
  auto run = [&](const wbik::Cost* cost) {
    wbik::TaskSet tasks;
    auto& tip = tasks.add<wbik::PositionTask>(model, "tip");
    wbik::Solver solver(model, tasks, cost);
    // Bent elbows: the sweep stays clear of the stretched arm's singularity, where the tip
    // would chatter between two configurations at the speed limits with or without the cost.
    Eigen::VectorXd q(model.nv());
    q << 0.3, -0.5, 0.3, 1.0, 0.3, -0.5;
    wbik::forwardKinematics(model, data, q);
    const Eigen::Vector3d start =
        wbik::framePoint(data, model.frameIndex("tip"), Eigen::Vector3d::Zero());
    double least = 1e9;
    for (int k = 0; k < 2000; ++k) {
      // Sweep the tip across the ball's side.
      tip.setReference(start + Eigen::Vector3d(0.0, 0.3 * std::sin(k * 1e-3 * M_PI), 0.0));
      EXPECT_TRUE(solver.step(data, q, 1e-2).ok());
      wbik::forwardKinematics(model, data, q);
      const auto closest = wbik::collision::closestPair(c, data.frame_pose);
      least = std::min(least, closest.result.distance);
    }
    return least;
  };
  const double without = run(nullptr);
  const wbik::CollisionCost cost(model, c, 0.1, 50.0);
  const double with = run(&cost);
  std::printf("least distance over the sweep: %.4f m without the cost, %.4f m with it\n", without,
              with);
  // The figures in docs/collision.md.
  EXPECT_NEAR(without, -0.089, 2e-3);
  EXPECT_NEAR(with, 0.017, 2e-3);
}

TEST(CollisionLoading, UrdfPrimitivesMeshesAndSrdfExclusions) {
  const std::string urdf = R"(<robot name="r">
    <link name="base"><collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
    <link name="upper"><collision name="upper_cyl"><origin xyz="0 0 0.1" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03" length="0.2"/></geometry></collision></link>
    <link name="lower"><collision><geometry><mesh filename="package://r/lower.stl"/></geometry></collision></link>
    <link name="hand"><collision><geometry><sphere radius="0.04"/></geometry></collision></link>
    <joint name="j1" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <joint name="j2" type="revolute"><parent link="upper"/><child link="lower"/><origin xyz="0 0 0.2"/>
      <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <joint name="j3" type="revolute"><parent link="lower"/><child link="hand"/><origin xyz="0 0 0.2"/>
      <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  </robot>)";
  const wbik::Model model = wbik::loadUrdfString(urdf);
  CollisionModel c = wbik::collision::loadUrdfCollisionString(model, urdf);
  ASSERT_EQ(c.shapes().size(), 3u);
  const auto& cyl = c.shapes()[static_cast<std::size_t>(c.shapeIndex("upper_cyl"))];
  EXPECT_EQ(cyl.shape.type(), wbik::collision::ShapeType::Cylinder);
  EXPECT_NEAR(cyl.placement.translation().z(), 0.1, 1e-15);
  EXPECT_NEAR(cyl.placement.linear().col(2).x(), 1.0, 1e-12);  // the axis turned onto x
  EXPECT_EQ(c.shapes()[static_cast<std::size_t>(c.shapeIndex("hand/collision0"))].shape.radius(),
            0.04);
  ASSERT_EQ(c.skippedGeometry().size(), 1u);
  EXPECT_EQ(c.skippedGeometry()[0].link, "lower");
  EXPECT_EQ(c.linksWithoutShapes(), std::vector<std::string>{"lower"});
  EXPECT_NE(c.summary().find("lower.stl"), std::string::npos) << c.summary();
  // base-hand and upper-hand (base-upper are adjacent).
  EXPECT_EQ(c.pairs().size(), 2u);
  wbik::collision::applySrdfString(
      c,
      R"(<robot name="r"><disable_collisions link1="base" link2="hand" reason="Never"/></robot>)");
  EXPECT_EQ(c.pairs().size(), 1u);
  try {
    wbik::collision::applySrdfString(
        c, R"(<robot name="r"><disable_collisions link1="hnd" link2="base"/></robot>)");
    FAIL();
  } catch (const wbik::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("hand"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("disable_collisions"), std::string::npos) << e.what();
  }
  EXPECT_THROW(wbik::collision::applySrdfString(c, "<robot"), wbik::ModelError);
  EXPECT_THROW(wbik::collision::applySrdfFile(c, "/nonexistent.srdf"), wbik::ModelError);
  EXPECT_THROW(
      wbik::collision::loadUrdfCollisionString(
          model,
          R"(<robot name="r"><link name="base"><collision><geometry><sphere radius="-1"/></geometry></collision></link></robot>)"),
      wbik::ModelError);
}

TEST(CollisionLoading, UnitreeH1Primitives) {
  const std::string path = std::string(WBIK_SHARED_URDF_DIR) + "/unitree_h1.urdf";
  if (!std::ifstream(path)) GTEST_SKIP() << path << " not found";
  const wbik::Model model = wbik::loadUrdfFile(path);
  const CollisionModel c = wbik::collision::loadUrdfCollisionFile(model, path);
  EXPECT_EQ(c.shapes().size(), 23u);  // the file's 23 <collision> primitives
  EXPECT_TRUE(c.skippedGeometry().empty());
  EXPECT_EQ(c.pairs().size(), 219u);
  EXPECT_EQ(c.linksWithoutShapes(), (std::vector<std::string>{"imu_link", "logo_link"}));
  std::printf("unitree_h1: %s\n", c.summary().c_str());
  // The broad phase leaves few narrow-phase distances (docs/collision.md: about 5 of 219) and
  // finds the brute-force closest pair.
  wbik::Data data(model);
  std::mt19937 rng(5);
  long checked = 0;
  for (int k = 0; k < 64; ++k) {
    wbik::forwardKinematics(model, data, wbik::randomConfiguration(model, rng));
    const auto fast = wbik::collision::closestPair(c, data.frame_pose);
    const auto brute = wbik::collision::closestPair(c, data.frame_pose, false);
    EXPECT_EQ(fast.pair, brute.pair);
    EXPECT_EQ(fast.result.distance, brute.result.distance);
    checked += fast.checked;
  }
  EXPECT_LT(checked / 64.0, 10.0);
}

}  // namespace
