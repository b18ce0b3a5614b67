// Interval rates in physical time: alpha of eq. 10 / 11 = rate * dt, and the default speed cap
// (the narrowest width of the interval per DisplacementInterval::kDefaultCrossingTime). The
// pouring scenario, whose rates were always "per second times dt", runs exactly as with the
// per-step widths and no cap: the default cap never binds there.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "pouring_scenario.hpp"
#include "support/command_tasks.hpp"
#include "support/test_support.hpp"
#include "wbik/intervals/box_interval.hpp"
#include "wbik/intervals/cone_interval.hpp"
#include "wbik/intervals/ellipsoid_interval.hpp"
#include "wbik/intervals/scalar_interval.hpp"

namespace {

using wbik::DisplacementInterval;
using wbik_test::AxisCommandTask;
using wbik_test::VectorCommandTask;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kCrossing = DisplacementInterval::kDefaultCrossingTime;

TEST(IntervalUnits, TheStepWidthIsTheRateTimesTheControlPeriod) {
  wbik::BoxInterval box(Eigen::Vector3d(0.02, 0.02, 0.04), 0.02, 0.002);
  EXPECT_EQ(box.rate(), 0.02);
  EXPECT_EQ(box.controlPeriod(), 0.002);
  EXPECT_EQ(box.stepWidth(), 0.02 * 0.002);  // eq. 10: alpha per step
  box.setControlPeriod(0.001);               // the rate and the speed are kept
  EXPECT_EQ(box.rate(), 0.02);
  EXPECT_EQ(box.stepWidth(), 0.02 * 0.001);
  EXPECT_DOUBLE_EQ(box.maxStep(), 0.04 / kCrossing * 0.001);
  box.setRate(0.5);
  EXPECT_EQ(box.stepWidth(), 0.5 * 0.001);
  // One step of eq. 10 below the cap (0.4 mm here): exactly -alpha * gradient.
  VectorCommandTask task(3);
  box.bind(task);
  task.resetCommand();
  const Eigen::Vector3d gradient(0.1, -0.2, 0.05);
  box.apply(gradient);
  EXPECT_EQ(box.displacement(), Eigen::Vector3d(-box.stepWidth() * gradient));
}

TEST(IntervalUnits, TheDefaultSpeedIsTheNarrowestWidthPerCrossingTime) {
  EXPECT_EQ(kCrossing, 0.1);
  const double dt = 0.004;
  // Box: the narrowest non-zero upper - lower (the zero-extent z axis does not count).
  wbik::BoxInterval box(Eigen::Vector3d(0.02, 0.05, 0.0), 0.5, dt);
  EXPECT_DOUBLE_EQ(box.maxSpeed(), 0.04 / kCrossing);
  EXPECT_DOUBLE_EQ(box.maxStep(), 0.04 / kCrossing * dt);
  box.setLimits(Eigen::Vector3d(-0.01, -0.05, 0.0), Eigen::Vector3d(0.0, 0.05, 0.0));
  EXPECT_DOUBLE_EQ(box.maxSpeed(), 0.01 / kCrossing);  // follows the shape
  box.setHalfSizes(Eigen::Vector3d(kInf, kInf, 0.0));
  EXPECT_EQ(box.maxSpeed(), kInf);  // nothing bounded: no default cap
  // The user's speed replaces the default, which comes back on request.
  box.setHalfSizes(Eigen::Vector3d(0.02, 0.02, 0.02));
  box.setMaxSpeed(0.01);
  EXPECT_EQ(box.maxSpeed(), 0.01);
  EXPECT_DOUBLE_EQ(box.maxStep(), 0.01 * dt);
  box.setHalfSizes(Eigen::Vector3d(0.5, 0.5, 0.5));
  EXPECT_EQ(box.maxSpeed(), 0.01);
  box.useDefaultMaxSpeed();
  EXPECT_DOUBLE_EQ(box.maxSpeed(), 1.0 / kCrossing);
  // Scalar, ellipsoid, cone.
  EXPECT_DOUBLE_EQ(wbik::ScalarInterval(-0.1, 0.3, 1.0, dt).maxSpeed(), 0.4 / kCrossing);
  EXPECT_DOUBLE_EQ(wbik::EllipsoidInterval(Eigen::Vector3d(0.3, 0.0, 0.1), 1.0, dt).maxSpeed(),
                   0.2 / kCrossing);
  wbik::ConeInterval cone(0.25, 1.0, dt);
  EXPECT_DOUBLE_EQ(cone.maxSpeed(), 0.5 / kCrossing);
  cone.setMaxAngle(0.1);
  EXPECT_DOUBLE_EQ(cone.maxSpeed(), 0.2 / kCrossing);
}

TEST(IntervalUnits, ALargeGradientMovesTheCommandByTheCapAlongItsDirection) {
  const double dt = 0.004;
  VectorCommandTask task(3);
  wbik::BoxInterval box(Eigen::Vector3d(0.02, 0.02, 0.0), 0.5, dt);
  box.bind(task);
  task.resetCommand();
  const Eigen::Vector3d gradient(300.0, -400.0, 0.0);  // uncapped: 0.5 m in one step
  box.apply(gradient);
  EXPECT_NEAR(box.displacement().norm(), 0.04 / kCrossing * dt, 1e-15);
  EXPECT_NEAR(box.displacement().normalized().dot(-gradient.normalized()), 1.0, 1e-15);
  // The cone: the axis turns by exactly the capped angle.
  AxisCommandTask axis_task;
  wbik::ConeInterval cone(0.3, 1.0, dt);
  cone.bind(axis_task);
  axis_task.resetCommand();
  cone.apply(Eigen::Vector2d(0.0, 50.0));  // uncapped: 0.2 rad in one step
  EXPECT_NEAR(cone.displacementAngle(), 0.6 / kCrossing * dt, 1e-13);
  // Without the cap the same gradients cross the box and reach the cone's rim in one step.
  wbik::BoxInterval uncapped(Eigen::Vector3d(0.02, 0.02, 0.0), 0.5, dt);
  uncapped.setMaxSpeed(kInf);
  uncapped.bind(task);
  task.resetCommand();
  uncapped.apply(gradient);
  EXPECT_EQ(uncapped.displacement(), Eigen::Vector3d(-0.02, 0.02, 0.0));
}

TEST(IntervalUnits, InvalidRatesPeriodsAndSpeedsThrowAndKeepTheSettings) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(wbik::BoxInterval(Eigen::Vector2d(0.1, 0.1), 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(wbik::ConeInterval(0.1, 1.0, -0.001), std::invalid_argument);
  EXPECT_THROW(wbik::ScalarInterval(-0.1, 0.1, 1.0, kInf), std::invalid_argument);
  EXPECT_THROW(wbik::EllipsoidInterval(Eigen::Vector2d(0.1, 0.1), nan, 0.001),
               std::invalid_argument);
  wbik::BoxInterval box(Eigen::Vector2d(0.1, 0.1), 1.0, 0.001);
  EXPECT_THROW(box.setControlPeriod(nan), std::invalid_argument);
  EXPECT_THROW(box.setControlPeriod(0.0), std::invalid_argument);
  EXPECT_THROW(box.setRate(-1.0), std::invalid_argument);
  EXPECT_THROW(box.setMaxSpeed(0.0), std::invalid_argument);
  EXPECT_THROW(box.setMaxSpeed(nan), std::invalid_argument);
  EXPECT_EQ(box.controlPeriod(), 0.001);
  EXPECT_EQ(box.rate(), 1.0);
  EXPECT_DOUBLE_EQ(box.maxSpeed(), 0.2 / kCrossing);
}

// ---- The pouring scenario: rates per second times dt with the default cap, against the same
// widths given per step with no cap (the interval law before rates and caps existed).

using namespace wbik::pouring;

const wbik::Model& asimo() {
  static const wbik::Model m = makeModel(wbik_test::modelPath("asimo21.urdf"));
  return m;
}

/// The scenario with its intervals stated per step: dt = 1 s makes the rate alpha, no cap.
void usePerStepWidthsWithoutCap(Scenario& s) {
  const Settings& st = s.settings();
  if (DisplacementInterval* box = s.box()) {
    box->setControlPeriod(1.0);
    box->setRate(st.position_step * st.dt);
    box->setMaxSpeed(kInf);
  }
  if (DisplacementInterval* cone = s.cone()) {
    cone->setControlPeriod(1.0);
    cone->setRate(st.attitude_step * st.dt);
    cone->setMaxSpeed(kInf);
  }
}

struct Comparison {
  double max_q_difference = 0.0;
  double peak_cost_difference = 0.0;
  double box_speed = 0.0, cone_speed = 0.0;  // of the command, m/s and rad/s, in the new run
};

Comparison compare(const Intervals& intervals, double box_max_speed = 0.0) {
  const Settings settings;
  Scenario rates(asimo(), intervals, settings), widths(asimo(), intervals, settings);
  usePerStepWidthsWithoutCap(widths);
  if (box_max_speed > 0.0 && rates.box()) rates.box()->setMaxSpeed(box_max_speed);
  Comparison c;
  double peak_rates = 0.0, peak_widths = 0.0;
  Eigen::Vector3d box_before = Eigen::Vector3d::Zero(), axis_before = Eigen::Vector3d::UnitZ();
  const int steps = static_cast<int>(std::lround(settings.duration / settings.dt));
  for (int k = 0; k < steps; ++k) {
    EXPECT_TRUE(rates.step().ok());
    EXPECT_TRUE(widths.step().ok());
    c.max_q_difference =
        std::max(c.max_q_difference, (rates.q() - widths.q()).cwiseAbs().maxCoeff());
    if (rates.time() > settings.settle_time) {
      peak_rates = std::max(peak_rates, rates.cost());
      peak_widths = std::max(peak_widths, widths.cost());
    }
    if (const wbik::BoxInterval* b = rates.box()) {
      c.box_speed = std::max(c.box_speed, (b->displacement() - box_before).norm() / settings.dt);
      box_before = b->displacement();
    }
    if (const wbik::ConeInterval* cone = rates.cone()) {
      c.cone_speed =
          std::max(c.cone_speed,
                   wbik::unit_sphere::angleBetween(cone->commandAxis(), axis_before) / settings.dt);
      axis_before = cone->commandAxis();
    }
  }
  c.peak_cost_difference = std::abs(peak_rates - peak_widths);
  return c;
}

TEST(IntervalUnits, PouringRunsAsWithPerStepWidthsInEveryPaperCase) {
  for (const Intervals& intervals : paperCases()) {
    const Comparison c = compare(intervals);
    EXPECT_LE(c.max_q_difference, 1e-9) << "cone " << intervals.cone_deg;
    // In fact bit for bit: both compute alpha as one product (rate * dt, and (rate * dt) * 1 s),
    // and a cap that does not bind changes no bit.
    EXPECT_EQ(c.max_q_difference, 0.0);
    EXPECT_LE(c.peak_cost_difference, 1e-9);
    // The default caps: 40 mm / 0.1 s = 0.4 m/s (the +-20 mm axes) and 30 deg / 0.1 s = 5.2
    // rad/s; the commands move at most 0.124 m/s and 0.78 rad/s (measured).
    const Settings st;
    Scenario s(asimo(), intervals, st);
    if (s.box()) {
      EXPECT_DOUBLE_EQ(s.box()->maxSpeed(), 2.0 * intervals.xy_mm * 1e-3 / kCrossing);
      EXPECT_LT(c.box_speed, 0.5 * s.box()->maxSpeed());
    }
    if (s.cone()) {
      EXPECT_DOUBLE_EQ(s.cone()->maxSpeed(), 2.0 * intervals.cone_deg * kDeg / kCrossing);
      EXPECT_LT(c.cone_speed, 0.5 * s.cone()->maxSpeed());
    }
  }
}

TEST(IntervalUnits, TheComparisonSeesACapThatBindsInThePouringRun) {
  // Case 4's box command peaks at 0.124 m/s: a cap of 0.05 m/s changes the run, and the
  // comparison above would have shown it.
  const Comparison c = compare(paperCases()[3], 0.05);
  EXPECT_GT(c.max_q_difference, 1e-6);
}

}  // namespace
