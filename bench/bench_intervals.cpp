// BM_IntervalApply: one apply() of the box and the cone interval on their own (no kinematics),
// with the default speed cap (not binding, as in the pouring run, or binding) and without a cap.
// The cap costs a squared norm and a comparison per step when it does not bind, and a square
// root and a scaling when it does.

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <limits>

#include "bench_support.hpp"
#include "wbik/intervals/box_interval.hpp"
#include "wbik/intervals/cone_interval.hpp"
#include "wbik/task.hpp"

namespace wbik_bench {
namespace {

class PointCommand : public wbik::VectorTask {
 public:
  PointCommand() : VectorTask("point", 3, 3) {}
  void update(const wbik::Model&, const wbik::Data&, Eigen::Ref<Eigen::MatrixXd>) override {}
};

class AxisCommand : public wbik::AxisTask {
 public:
  AxisCommand() : AxisTask("axis") {}
  void update(const wbik::Model&, const wbik::Data&, Eigen::Ref<Eigen::MatrixXd>) override {}
  void error(Eigen::Ref<Eigen::VectorXd> error) const override { error.setZero(); }
};

enum class Cap { DefaultNotBinding, DefaultBinding, Off };

/// The pouring box (+-20 mm, +-40 mm) at 500 Hz. The gradient alternates its sign, so the
/// command moves back and forth inside; its size decides whether the default cap binds.
void boxApply(benchmark::State& state, Cap cap) {
  const double dt = 0.002;
  PointCommand task;
  wbik::BoxInterval box(Eigen::Vector3d(0.02, 0.02, 0.04), 0.02, dt);
  if (cap == Cap::Off) box.setMaxSpeed(std::numeric_limits<double>::infinity());
  box.bind(task);
  // 0.02 m^2/s * 10 /m = 0.2 m/s: below the default 0.4 m/s; * 100 /m: above.
  const double size = cap == Cap::DefaultBinding ? 100.0 : 10.0;
  Eigen::VectorXd gradient = Eigen::Vector3d(0.6, -0.48, 0.64) * size;
  for (auto _ : state) {
    task.resetCommand();
    box.apply(gradient);
    gradient = -gradient;
    benchmark::DoNotOptimize(task.command().data());
  }
}

/// The pouring cone (15 deg) at 500 Hz; 0.4 rad^2/s * 5 /rad = 2 rad/s (default cap 5.2 rad/s)
/// or * 50 /rad = 20 rad/s.
void coneApply(benchmark::State& state, Cap cap) {
  const double dt = 0.002;
  AxisCommand task;
  task.setReferenceAxis(Eigen::Vector3d::UnitZ());
  wbik::ConeInterval cone(15.0 * 3.14159265358979323846 / 180.0, 0.4, dt);
  if (cap == Cap::Off) cone.setMaxSpeed(std::numeric_limits<double>::infinity());
  cone.bind(task);
  const double size = cap == Cap::DefaultBinding ? 50.0 : 5.0;
  Eigen::VectorXd gradient = Eigen::Vector2d(0.8, -0.6) * size;
  for (auto _ : state) {
    task.resetCommand();
    cone.apply(gradient);
    gradient = -gradient;
    benchmark::DoNotOptimize(task.commandAxis().data());
  }
}

}  // namespace

void registerIntervalBenchmarks() {
  benchmark::RegisterBenchmark("BM_IntervalApply/box/default_cap", boxApply,
                               Cap::DefaultNotBinding);
  benchmark::RegisterBenchmark("BM_IntervalApply/box/default_cap_binding", boxApply,
                               Cap::DefaultBinding);
  benchmark::RegisterBenchmark("BM_IntervalApply/box/uncapped", boxApply, Cap::Off);
  benchmark::RegisterBenchmark("BM_IntervalApply/cone/default_cap", coneApply,
                               Cap::DefaultNotBinding);
  benchmark::RegisterBenchmark("BM_IntervalApply/cone/default_cap_binding", coneApply,
                               Cap::DefaultBinding);
  benchmark::RegisterBenchmark("BM_IntervalApply/cone/uncapped", coneApply, Cap::Off);
}

}  // namespace wbik_bench
