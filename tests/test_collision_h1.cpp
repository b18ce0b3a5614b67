// unitree_h1 (shared/urdf, primitives only) reaching random hand targets for 20 000 steps: with
// the joint-limit cost alone, with the collision cost beside it, and with the hard distance
// constraints. The hands track in all three runs. With the tasks strictly first, a cost in the
// null space cannot stop a collision the hand paths demand: the first two runs reach their own
// non-excluded pairs (docs/collision.md gives the counts). The distance constraints, held above
// the tasks, keep every pair apart in all 20 000 steps.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "wbik/collision/collision_loading.hpp"
#include "wbik/collision_constraint.hpp"
#include "wbik/collision_cost.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model_builder.hpp"
#include "wbik/random_configuration.hpp"
#include "wbik/solver.hpp"
#include "wbik/tasks/position_task.hpp"
#include "wbik/urdf.hpp"
#include "wbik/weighted_cost_sum.hpp"

namespace {

struct RunResult {
  int penetrating_steps = 0;
  double deepest = 0.0;         // most negative distance
  double closest = 1e9;         // least distance over every step
  double tracking_error = 0.0;  // mean over the last step of each target
};

TEST(CollisionH1, HandsTrackAndTheDistanceConstraintsKeepEveryPairApart) {
  const std::string path = std::string(WBIK_SHARED_URDF_DIR) + "/unitree_h1.urdf";
  if (!std::ifstream(path)) GTEST_SKIP() << path << " not found";
  wbik::ModelBuilder builder(wbik::parseUrdfFile(path));
  builder.addFrame("left_hand", "left_elbow_link",
                   Eigen::Isometry3d(Eigen::Translation3d(0.3, 0, 0)));
  builder.addFrame("right_hand", "right_elbow_link",
                   Eigen::Isometry3d(Eigen::Translation3d(0.3, 0, 0)));
  const wbik::Model model = builder.build();
  const wbik::collision::CollisionModel shapes =
      wbik::collision::loadUrdfCollisionFile(model, path);
  const int left = model.frameIndex("left_hand"), right = model.frameIndex("right_hand");

  // Reachable targets: the hands at random configurations whose own pairs are apart.
  std::mt19937 rng(17);
  wbik::Data data(model);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> targets;
  while (targets.size() < 100) {
    const Eigen::VectorXd q = wbik::randomConfiguration(model, rng, 0.1);
    wbik::forwardKinematics(model, data, q);
    if (wbik::collision::closestPair(shapes, data.frame_pose).result.distance < 0.02) continue;
    targets.emplace_back(wbik::framePoint(data, left, Eigen::Vector3d::Zero()),
                         wbik::framePoint(data, right, Eigen::Vector3d::Zero()));
  }

  const wbik::JointLimitCost limits(model);
  const wbik::CollisionCost collision(model, shapes, 0.1, 1.0);
  wbik::WeightedCostSum with_collision(model);
  with_collision.add(limits, 1.0).add(collision, 1000.0);

  auto run = [&](const wbik::Cost& cost, wbik::CollisionConstraint* constraint) {
    wbik::TaskSet tasks;
    auto& left_task = tasks.add<wbik::PositionTask>(model, "left_hand");
    auto& right_task = tasks.add<wbik::PositionTask>(model, "right_hand");
    wbik::Solver solver(model, tasks, &cost);
    solver.setCollisionConstraint(constraint);
    Eigen::VectorXd q = model.zeroPoints();
    RunResult result;
    wbik::forwardKinematics(model, data, q);
    Eigen::Vector3d from_l = wbik::framePoint(data, left, Eigen::Vector3d::Zero());
    Eigen::Vector3d from_r = wbik::framePoint(data, right, Eigen::Vector3d::Zero());
    const int steps_per_target = 200;  // 2 s at 100 Hz: 20 000 steps
    for (const auto& [to_l, to_r] : targets) {
      for (int k = 1; k <= steps_per_target; ++k) {
        const double s = std::min(1.0, 1.5 * k / steps_per_target);  // arrive, then hold
        const double blend = s * s * (3.0 - 2.0 * s);
        left_task.setReference(from_l + blend * (to_l - from_l));
        right_task.setReference(from_r + blend * (to_r - from_r));
        EXPECT_TRUE(solver.step(data, q, 1e-2).ok());
        wbik::forwardKinematics(model, data, q);
        const double d = wbik::collision::closestPair(shapes, data.frame_pose).result.distance;
        result.penetrating_steps += d < 0.0;
        result.deepest = std::min(result.deepest, d);
        result.closest = std::min(result.closest, d);
      }
      result.tracking_error +=
          (wbik::framePoint(data, left, Eigen::Vector3d::Zero()) - to_l).norm() +
          (wbik::framePoint(data, right, Eigen::Vector3d::Zero()) - to_r).norm();
      from_l = to_l;
      from_r = to_r;
    }
    result.tracking_error /= 2.0 * static_cast<double>(targets.size());
    return result;
  };
  const RunResult without = run(limits, nullptr);
  const RunResult with = run(with_collision, nullptr);
  wbik::CollisionConstraintOptions options;
  options.safety_distance = 0.01;
  options.influence_distance = 0.05;
  wbik::CollisionConstraint constraint(model, shapes, options);
  const RunResult held = run(limits, &constraint);
  std::printf(
      "penetrating steps of 20000: %d without the collision cost (deepest %.4f m), %d with "
      "it (deepest %.4f m); mean final hand error %.4f m / %.4f m\n",
      without.penetrating_steps, without.deepest, with.penetrating_steps, with.deepest,
      without.tracking_error, with.tracking_error);
  // Measured 0.077 m and 0.048 m (0.36 m when one scale held both hands back at a limit).
  EXPECT_LT(without.tracking_error, 0.1);
  EXPECT_LT(with.tracking_error, 0.1);
  std::printf(
      "with the distance constraints: %d penetrating steps, closest %.4f m, mean final hand "
      "error %.4f m\n",
      held.penetrating_steps, held.closest, held.tracking_error);
  // Without the constraints the runs reach their own pairs; with them, not once in 20 000 steps.
  EXPECT_GT(without.penetrating_steps, 100);
  EXPECT_GT(with.penetrating_steps, 0);
  EXPECT_EQ(held.penetrating_steps, 0);
  EXPECT_GT(held.closest, 0.0);
  EXPECT_LT(held.tracking_error, 0.1);
  // The figures docs/collision.md gives: closest 0.0039 m, mean final hand error 0.064 m.
  EXPECT_NEAR(held.closest, 0.0039, 0.0005);
  EXPECT_NEAR(held.tracking_error, 0.064, 0.005);
}

}  // namespace
