// BM_ConstrainedStep/h1: one Solver::step of unitree_h1 with both hands' positions, the joint-limit
// cost and the self-collision distance constraints (d_s 0.01 m, d_i 0.05 m), on 256 states of the
// 20 000-step run of tests/test_collision_h1.cpp where some pair was within d_i;
// BM_ConstrainedStep/h1_unconstrained: the same steps without the constraints. Counters: the
// pairs within d_i and the rows held per step.

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "bench_support.hpp"
#include "wbik/collision/collision_loading.hpp"
#include "wbik/collision/pair_search.hpp"
#include "wbik/collision_constraint.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model_builder.hpp"
#include "wbik/random_configuration.hpp"
#include "wbik/solver.hpp"
#include "wbik/tasks/position_task.hpp"
#include "wbik/urdf.hpp"

namespace wbik_bench {
namespace {

struct ConstrainedCase {
  ConstrainedCase(wbik::Model m, const std::string& path)
      : model(std::move(m)), shapes(wbik::collision::loadUrdfCollisionFile(model, path)) {}
  wbik::Model model;
  wbik::collision::CollisionModel shapes;
  std::unique_ptr<wbik::CollisionConstraint> constraint;
  struct State {
    Eigen::VectorXd q;
    Eigen::Vector3d left, right;
  };
  std::vector<State> states;
};

wbik::Model h1Model(const std::string& path) {
  wbik::ModelBuilder builder(wbik::parseUrdfFile(path));
  builder.addFrame("left_hand", "left_elbow_link",
                   Eigen::Isometry3d(Eigen::Translation3d(0.3, 0, 0)));
  builder.addFrame("right_hand", "right_elbow_link",
                   Eigen::Isometry3d(Eigen::Translation3d(0.3, 0, 0)));
  return builder.build();
}

void constrainedStep(benchmark::State& state, ConstrainedCase& c, bool constrained) {
  wbik::TaskSet tasks;
  auto& left = tasks.add<wbik::PositionTask>(c.model, "left_hand");
  auto& right = tasks.add<wbik::PositionTask>(c.model, "right_hand");
  const wbik::JointLimitCost limits(c.model);
  wbik::Solver solver(c.model, tasks, &limits);
  if (constrained) solver.setCollisionConstraint(c.constraint.get());
  wbik::Data data(c.model);
  Eigen::VectorXd q = c.states.front().q;
  std::size_t k = 0;
  double pairs = 0.0, active = 0.0;
  for (auto _ : state) {
    const ConstrainedCase::State& s = c.states[k];
    q = s.q;
    left.setReference(s.left);
    right.setReference(s.right);
    const wbik::SolverStatus status = solver.step(data, q, 1e-2);
    if (!status.ok()) state.SkipWithError("the step failed");
    pairs += status.distances.pairs;
    active += status.distances.active;
    benchmark::DoNotOptimize(q.data());
    k = k + 1 == c.states.size() ? 0 : k + 1;
  }
  state.counters["pairs_per_step"] = benchmark::Counter(pairs, benchmark::Counter::kAvgIterations);
  state.counters["held_per_step"] = benchmark::Counter(active, benchmark::Counter::kAvgIterations);
}

}  // namespace

void registerConstrainedBenchmarks() {
  const std::string path = std::string(WBIK_SHARED_URDF_DIR) + "/unitree_h1.urdf";
  if (!std::filesystem::exists(path)) {
    std::fprintf(stderr, "wbik_bench: %s not found, BM_ConstrainedStep/h1 skipped\n", path.c_str());
    return;
  }
  static std::unique_ptr<ConstrainedCase> c;
  c = std::make_unique<ConstrainedCase>(h1Model(path), path);
  wbik::CollisionConstraintOptions options;
  options.safety_distance = 0.01;
  options.influence_distance = 0.05;
  c->constraint = std::make_unique<wbik::CollisionConstraint>(c->model, c->shapes, options);
  // The run of tests/test_collision_h1.cpp, recording the states with a pair near.
  const wbik::Model& model = c->model;
  const int left = model.frameIndex("left_hand"), right = model.frameIndex("right_hand");
  std::mt19937 rng(17);
  wbik::Data data(model);
  wbik::TaskSet tasks;
  auto& left_task = tasks.add<wbik::PositionTask>(model, "left_hand");
  auto& right_task = tasks.add<wbik::PositionTask>(model, "right_hand");
  const wbik::JointLimitCost limits(model);
  wbik::Solver solver(model, tasks, &limits);
  solver.setCollisionConstraint(c->constraint.get());
  Eigen::VectorXd q = model.zeroPoints();
  wbik::forwardKinematics(model, data, q);
  Eigen::Vector3d from_l = wbik::framePoint(data, left, Eigen::Vector3d::Zero());
  Eigen::Vector3d from_r = wbik::framePoint(data, right, Eigen::Vector3d::Zero());
  for (int target = 0; target < 100 && c->states.size() < 256; ++target) {
    Eigen::VectorXd goal;
    do {
      goal = wbik::randomConfiguration(model, rng, 0.1);
      wbik::forwardKinematics(model, data, goal);
    } while (wbik::collision::closestPair(c->shapes, data.frame_pose).result.distance < 0.02);
    const Eigen::Vector3d to_l = wbik::framePoint(data, left, Eigen::Vector3d::Zero());
    const Eigen::Vector3d to_r = wbik::framePoint(data, right, Eigen::Vector3d::Zero());
    for (int k = 1; k <= 200; ++k) {
      const double s = std::min(1.0, 1.5 * k / 200);
      const double blend = s * s * (3.0 - 2.0 * s);
      const Eigen::Vector3d l = from_l + blend * (to_l - from_l);
      const Eigen::Vector3d r = from_r + blend * (to_r - from_r);
      left_task.setReference(l);
      right_task.setReference(r);
      const Eigen::VectorXd before = q;
      const wbik::SolverStatus status = solver.step(data, q, 1e-2);
      if (status.ok() && status.distances.pairs > 0 && c->states.size() < 256)
        c->states.push_back({before, l, r});
    }
    from_l = to_l;
    from_r = to_r;
  }
  if (c->states.empty()) {
    std::fprintf(stderr, "wbik_bench: BM_ConstrainedStep/h1: no state with a pair near\n");
    return;
  }
  benchmark::RegisterBenchmark("BM_ConstrainedStep/h1", constrainedStep, std::ref(*c), true);
  benchmark::RegisterBenchmark("BM_ConstrainedStep/h1_unconstrained", constrainedStep, std::ref(*c),
                               false);
}

}  // namespace wbik_bench
