// BM_Step6D/<robot>: one closed-loop solver step of a 6-D task, the world positions of both
// hands, with the joint-limit cost in the null space, on robots of growing size: how the cost
// of a step grows with the number of coordinates nv and of elementary joints. The _floating
// case puts TALOS on a floating root joint (a base on SE(3), integrated by the exponential map).
// BM_ConflictingStep/asimo21 adds a third task that pulls the left hand 5 cm away from the first
// task's target, so that every step is damped; _weighted gives it weight 4 (Task::setWeight):
// what the per-row damping of weighted tasks costs.

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "wbik/data.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/solver.hpp"
#include "wbik/task_set.hpp"
#include "wbik/tasks/position_task.hpp"
#include "wbik/urdf.hpp"

namespace wbik_bench {
namespace {

constexpr unsigned kSeed = 20240502;

struct Robot {
  const char* name;  // the case name's suffix
  std::string path;
  const char* left_hand;
  const char* right_hand;
  bool floating = false;  // on a floating root joint
};

/// The robots and the frames their 6-D task moves; the shared ones only when the corpus is there.
std::vector<Robot> robots() {
  return {{"asimo21", modelPath("asimo21.urdf"), "l_hand_ref", "r_hand_ref"},
          {"pr2", sharedUrdfPath("pr2.urdf"), "l_gripper_tool_frame", "r_gripper_tool_frame"},
          {"talos_full_v2", sharedUrdfPath("talos_full_v2.urdf"), "gripper_left_base_link",
           "gripper_right_base_link"},
          {"romeo", sharedUrdfPath("romeo.urdf"), "l_gripper", "r_gripper"},
          {"talos_full_v2_floating", sharedUrdfPath("talos_full_v2.urdf"), "gripper_left_base_link",
           "gripper_right_base_link", true}};
}

/// Everything one step needs, built once: the model, a solver on two position tasks whose
/// references are the hands' positions at the middle of the joint ranges.
struct HandsStep {
  wbik::Model model;
  wbik::Data data{model};
  wbik::JointLimitCost cost{model};
  wbik::TaskSet tasks;
  std::unique_ptr<wbik::Solver> solver;
  Pool<Eigen::VectorXd> pool = configurationPool(model, kSeed);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());

  static wbik::UrdfOptions options(const Robot& robot) {
    wbik::UrdfOptions o;
    if (robot.floating) o.root_joint = wbik::RootJoint::Floating;
    return o;
  }
  /// conflict: 0 none, 1 a third task pulling the left hand elsewhere, 2 that task of weight 4.
  explicit HandsStep(const Robot& robot, int conflict = 0)
      : model(wbik::loadUrdfFile(robot.path, options(robot))) {
    auto& left = tasks.add<wbik::PositionTask>(model, robot.left_hand);
    auto& right = tasks.add<wbik::PositionTask>(model, robot.right_hand);
    wbik::forwardKinematics(model, data, model.zeroPoints());
    left.setReference(wbik::framePoint(data, left.frame(), Eigen::Vector3d::Zero()));
    right.setReference(wbik::framePoint(data, right.frame(), Eigen::Vector3d::Zero()));
    if (conflict > 0) {
      auto& pull = tasks.add<wbik::PositionTask>(model, robot.left_hand);
      pull.setReference(left.reference() + Eigen::Vector3d(0.05, 0.0, 0.0));
      if (conflict == 2) pull.setWeight(4.0);
    }
    solver = std::make_unique<wbik::Solver>(model, tasks, &cost);
    q = pool[0];
    const wbik::SolverStatus status = solver->step(data, q, 1e-3);
    if (!status.ok()) fail(std::string("the 6-D step fails on ") + robot.name);
    if (conflict > 0 && !status.damped)
      fail(std::string("the conflicting step is not damped on ") + robot.name);
  }
};

void step6D(benchmark::State& state, HandsStep& step) {
  double saturated = 0.0;
  for (auto _ : state) {
    step.q = step.pool.next();
    const wbik::SolverStatus status = step.solver->step(step.data, step.q, 1e-3);
    saturated += status.saturation.count;
    benchmark::DoNotOptimize(step.q.data());
    benchmark::ClobberMemory();
  }
  // The pool's random configurations are far from the targets: most steps reach speed limits.
  state.counters["saturated_per_step"] =
      benchmark::Counter(saturated, benchmark::Counter::kAvgIterations);
  state.counters["nq"] = step.model.nq();
  state.counters["nv"] = step.model.nv();
  state.counters["joints"] = step.model.numJoints();
  state.counters["frames"] = step.model.numFrames();
}

}  // namespace

void registerScalingBenchmarks() {
  static std::vector<std::unique_ptr<HandsStep>> steps;
  for (const Robot& robot : robots()) {
    if (!std::filesystem::exists(robot.path)) {
      std::fprintf(stderr, "wbik_bench: %s not found, BM_Step6D/%s skipped\n", robot.path.c_str(),
                   robot.name);
      continue;
    }
    steps.push_back(std::make_unique<HandsStep>(robot));
    benchmark::RegisterBenchmark((std::string("BM_Step6D/") + robot.name).c_str(), step6D,
                                 std::ref(*steps.back()));
  }
  const Robot asimo = robots().front();
  for (int conflict : {1, 2}) {
    steps.push_back(std::make_unique<HandsStep>(asimo, conflict));
    benchmark::RegisterBenchmark(
        conflict == 1 ? "BM_ConflictingStep/asimo21" : "BM_ConflictingStep/asimo21_weighted",
        step6D, std::ref(*steps.back()));
  }
}

}  // namespace wbik_bench
