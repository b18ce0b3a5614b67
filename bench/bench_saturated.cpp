// BM_SaturatedStep/<k>: one Solver::step on asimo21 with both hands' poses (two PoseTasks, 12
// rows) and the joint-limit cost, from a posture where eq. 2 leaves the q-dot box so that
// exactly k coordinates end up saturated (k = 1, 3, 6; k = 0 is the same step with no limit
// reached): the cost of the saturated solve against BM_PouringStep/within_limits of the same
// run (docs/performance.md).
//
// The posture and the hand targets are fixed; the k saturated coordinates come from velocity
// limits set on a copy of the model: the k coordinates eq. 2 moves fastest get half their eq. 2
// speed as limit, the others ten times theirs (plus 1 rad/s). The set-up checks that exactly k
// are saturated and that the tasks are still met (task scale 1), and fails otherwise.

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/model_builder.hpp"
#include "wbik/solver.hpp"
#include "wbik/tasks/pose_task.hpp"
#include "wbik/urdf.hpp"

namespace wbik_bench {
namespace {

constexpr double kDt = 0.002;  // the pouring example's 500 Hz

/// The two hands' poses moved by a few millimetres and degrees from `data`'s.
void setTargets(wbik::PoseTask& left, wbik::PoseTask& right, const wbik::Model& model,
                const wbik::Data& data) {
  const Eigen::Isometry3d l = data.frame_pose[std::size_t(model.frameIndex("l_hand_ref"))];
  const Eigen::Isometry3d r = data.frame_pose[std::size_t(model.frameIndex("r_hand_ref"))];
  Eigen::Isometry3d l_target = l, r_target = r;
  l_target.translation() += Eigen::Vector3d(0.004, 0.002, 0.003);
  r_target.translation() += Eigen::Vector3d(0.003, -0.003, -0.002);
  l_target.linear() =
      Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY()).toRotationMatrix() * l.linear();
  r_target.linear() =
      Eigen::AngleAxisd(-0.01, Eigen::Vector3d::UnitX()).toRotationMatrix() * r.linear();
  left.setReference(l_target);
  right.setReference(r_target);
}

struct SaturatedStep {
  std::unique_ptr<wbik::Model> model;
  std::unique_ptr<wbik::TaskSet> tasks;
  std::unique_ptr<wbik::JointLimitCost> cost;
  std::unique_ptr<wbik::Solver> solver;
  std::unique_ptr<wbik::Data> data;
  Eigen::VectorXd q_start, q, qdot_;

  explicit SaturatedStep(int k) {
    const wbik::ModelSpec spec = wbik::parseUrdfFile(modelPath("asimo21.urdf"));
    const wbik::Model plain = wbik::ModelBuilder(spec).build();
    // Eq. 2 at the posture, without limits.
    qdot_ = unconstrainedVelocity(plain);
    std::vector<int> order(static_cast<std::size_t>(plain.nv()));
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return std::abs(qdot_[a]) > std::abs(qdot_[b]); });
    // The fastest coordinates whose saturation the others can make up for (a wrist may be the
    // only joint for one direction of its hand's rotation: saturating it would scale the task).
    std::vector<int> chosen;
    wbik::SolverStatus status;
    for (int c : order) {
      if (static_cast<int>(chosen.size()) == k) break;
      chosen.push_back(c);
      status = configure(spec, plain, chosen);
      const bool exact = status.ok() &&
                         status.saturation.count == static_cast<int>(chosen.size()) &&
                         status.saturation.task_scale == 1.0;
      if (!exact) chosen.pop_back();
    }
    status = configure(spec, plain, chosen);
    if (!status.ok() || status.saturation.count != k || status.saturation.task_scale != 1.0) {
      char line[512];
      wbik::describe(status.saturation, &model->velocityNames(), line, sizeof line);
      fail("BM_SaturatedStep/" + std::to_string(k) + ": expected " + std::to_string(k) +
           " saturated coordinates at task scale 1, got: " + line);
    }
    char line[512];
    wbik::describe(status.saturation, &model->velocityNames(), line, sizeof line);
    std::fprintf(stderr, "wbik_bench: BM_SaturatedStep/%d: %s\n", k, line);
  }

  // The model with velocity limits that saturate `chosen` (half their eq. 2 speed) and leave
  // the others room (ten times theirs plus 1 rad/s); the solver on it and its first step.
  wbik::SolverStatus configure(wbik::ModelSpec spec, const wbik::Model& plain,
                               const std::vector<int>& chosen) {
    for (wbik::JointSpec& j : spec.joints) {
      if (j.type != wbik::JointType::Revolute && j.type != wbik::JointType::Prismatic) continue;
      if (j.mimic) continue;
      const int c = plain.dofIndex(j.name);
      const bool saturated = std::find(chosen.begin(), chosen.end(), c) != chosen.end();
      j.velocity = saturated ? 0.5 * std::abs(qdot_[c]) : 10.0 * std::abs(qdot_[c]) + 1.0;
    }
    solver.reset();
    model = std::make_unique<wbik::Model>(wbik::ModelBuilder(spec).build());
    build(*model, true);
    return step();
  }

  Eigen::VectorXd unconstrainedVelocity(const wbik::Model& m) {
    build(m, false);
    if (!step().ok()) fail("BM_SaturatedStep: the step without limits fails");
    const Eigen::VectorXd qdot = solver->jointVelocity();
    return qdot;
  }

  void build(const wbik::Model& m, bool limits) {
    solver.reset();
    tasks = std::make_unique<wbik::TaskSet>();
    auto& left = tasks->add<wbik::PoseTask>(m, "l_hand_ref");
    auto& right = tasks->add<wbik::PoseTask>(m, "r_hand_ref");
    cost = std::make_unique<wbik::JointLimitCost>(m);
    wbik::SolverOptions options;
    options.clamp_velocity = options.clamp_position = limits;
    solver = std::make_unique<wbik::Solver>(m, *tasks, cost.get(), options);
    data = std::make_unique<wbik::Data>(m);
    q_start = m.zeroPoints();
    wbik::forwardKinematics(m, *data, q_start);
    setTargets(left, right, m, *data);
  }

  wbik::SolverStatus step() {
    q = q_start;
    return solver->step(*data, q, kDt);
  }
};

void saturatedStep(benchmark::State& state, SaturatedStep& s) {
  double saturated = 0.0;
  for (auto _ : state) {
    const wbik::SolverStatus status = s.step();
    saturated += status.saturation.count;
    benchmark::DoNotOptimize(s.q.data());
    benchmark::ClobberMemory();
  }
  state.counters["saturated"] = benchmark::Counter(saturated, benchmark::Counter::kAvgIterations);
}

}  // namespace

void registerSaturatedBenchmarks() {
  static std::vector<std::unique_ptr<SaturatedStep>> steps;
  for (int k : {0, 1, 3, 6}) {
    steps.push_back(std::make_unique<SaturatedStep>(k));
    benchmark::RegisterBenchmark(("BM_SaturatedStep/" + std::to_string(k)).c_str(), saturatedStep,
                                 std::ref(*steps.back()));
  }
}

}  // namespace wbik_bench
