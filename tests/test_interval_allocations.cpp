// The per-step calls of every displacement interval are real-time safe: apply(), reset() and the
// run-time setters make no heap allocation once the interval is bound, also when clipping. Each
// run first shows that the counter counts (-1 when it does not).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "support/allocation_counter.hpp"
#include "support/command_tasks.hpp"
#include "support/per_step_units.hpp"
#include "wbik/intervals/box_interval.hpp"
#include "wbik/intervals/cone_interval.hpp"
#include "wbik/intervals/ellipsoid_interval.hpp"
#include "wbik/intervals/scalar_interval.hpp"

using wbik_test::AxisCommandTask;
using wbik_test::VectorCommandTask;

using wbik_test::kPerStep;

namespace {

/// Gradients large enough to hit the boundary often, drawn before any counting starts.
std::vector<Eigen::VectorXd> randomGradients(int size, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<Eigen::VectorXd> gradients;
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd g(size);
    for (int i = 0; i < size; ++i)
      g[i] = uniform(rng);
    gradients.push_back(g);
  }
  return gradients;
}

/// The solver's per-step calls, with the interval resized and the reference moved mid-way.
template <class Task, class Interval, class Resize, class MoveReference>
long allocationsOfARun(Task& task, Interval& interval,
                       const std::vector<Eigen::VectorXd>& gradients, Resize resize,
                       MoveReference move_reference) {
  // The positive control: the counter counts in this binary, or a zero would prove nothing.
  if (wbik_test::missedControlAllocations() != 0) return -1;
  wbik_test::AllocationScope scope;
  for (std::size_t k = 0; k < gradients.size(); ++k) {
    if (k == gradients.size() / 2) resize();
    if (k % 3 == 0) move_reference(static_cast<double>(k));
    task.resetCommand();
    interval.apply(gradients[k]);
  }
  interval.reset();
  return scope.count();
}

TEST(IntervalAllocations, BoxIntervalStepsDoNotAllocate) {
  VectorCommandTask task(6);
  wbik::BoxInterval box(Eigen::Matrix<double, 6, 1>::Constant(0.3), 0.7, kPerStep);
  box.setSlowDownBand(0.1);
  box.setMaxSpeed(0.2);
  box.bind(task);
  const Eigen::Matrix<double, 6, 1> smaller = Eigen::Matrix<double, 6, 1>::Constant(0.1);
  Eigen::Matrix<double, 6, 1> reference;
  EXPECT_EQ(allocationsOfARun(
                task, box, randomGradients(6, 500, 1),
                [&] {
                  box.setHalfSizes(smaller);
                  box.setControlPeriod(0.5);  // rates and speeds change without allocating
                  box.setRate(0.6);
                  box.useDefaultMaxSpeed();
                },
                [&](double t) {
                  reference.setConstant(t);
                  task.setReference(reference);
                }),
            0);
}

TEST(IntervalAllocations, ScalarIntervalStepsDoNotAllocate) {
  VectorCommandTask task(1);
  wbik::ScalarInterval interval(-0.2, 0.5, 0.4, kPerStep);
  interval.setSlowDownBand(0.3);
  interval.bind(task);
  EXPECT_EQ(allocationsOfARun(
                task, interval, randomGradients(1, 500, 2), [&] { interval.setLimits(-0.1, 0.1); },
                [&](double t) {
                  const Eigen::Matrix<double, 1, 1> reference(t);
                  task.setReference(reference);
                }),
            0);
}

TEST(IntervalAllocations, EllipsoidIntervalStepsDoNotAllocate) {
  VectorCommandTask task(4);
  wbik::EllipsoidInterval interval(Eigen::Vector4d(0.3, 0.1, 0.0, 0.5), 0.9, kPerStep);
  interval.setSlowDownBand(0.2);
  interval.setMaxSpeed(0.3);
  interval.bind(task);
  EXPECT_EQ(allocationsOfARun(
                task, interval, randomGradients(4, 500, 3),
                [&] { interval.setRadii(Eigen::Vector4d(0.05, 0.05, 0.05, 0.0)); },
                [&](double t) {
                  const Eigen::Vector4d reference = Eigen::Vector4d::Constant(t);
                  task.setReference(reference);
                }),
            0);
}

TEST(IntervalAllocations, ConeIntervalStepsDoNotAllocate) {
  AxisCommandTask task;
  wbik::ConeInterval cone(0.8, 1.5, kPerStep);
  cone.setSlowDownBand(0.2);
  cone.setMaxSpeed(0.5);
  cone.bind(task);
  task.setAuxiliaryRotation(
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, 3.0).normalized()).toRotationMatrix());
  EXPECT_EQ(
      allocationsOfARun(
          task, cone, randomGradients(2, 500, 4), [&] { cone.setMaxAngle(0.1); },
          [&](double t) { task.setReferenceAxis(Eigen::Vector3d(std::cos(t), std::sin(t), 0.5)); }),
      0);
}

}  // namespace
