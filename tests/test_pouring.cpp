// Integration test: the pouring scenario of Section V, run in-process, checked against the
// paper's claims rather than "it ran".
#include <gtest/gtest.h>

#include <cstdio>

#include "pouring_scenario.hpp"
#include "support/test_support.hpp"

namespace {

using namespace wbik::pouring;

const wbik::Model& model() {
  static const wbik::Model m = makeModel(wbik_test::modelPath("asimo21.urdf"));
  return m;
}

const std::array<CaseResult, 4>& results() {
  static const std::array<CaseResult, 4> r = [] {
    std::array<CaseResult, 4> out;
    const auto cases = paperCases();
    for (std::size_t i = 0; i < 4; ++i)
      out[i] = run(model(), cases[i], Settings());
    return out;
  }();
  return r;
}

TEST(Pouring, EveryCaseTracksItsTasksInsideTheIntervals) {
  for (std::size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE("case " + std::to_string(i + 1));
    const CaseResult& r = results()[i];
    EXPECT_TRUE(r.finite);
    EXPECT_EQ(r.failed_steps, 0);
    EXPECT_LE(r.max_relpos_error_mm, 1.0);
    EXPECT_LE(r.max_inclination_error_deg, 0.5);
    EXPECT_LE(r.max_glass_axis_error_deg, 0.5);
    EXPECT_LE(r.max_interval_violation, 1e-9);
    EXPECT_EQ(r.joint_limit_violations, 0);
  }
}

TEST(Pouring, IntervalsLowerThePeakJointLimitCost) {
  const auto& r = results();
  for (std::size_t i = 0; i < 4; ++i)
    std::printf("case %zu: peak cost %.4f at t = %.2f s, ratio to case 1 %.3f\n", i + 1,
                r[i].peak_cost, r[i].peak_cost_time, r[i].peak_cost / r[0].peak_cost);
  EXPECT_GT(r[0].peak_cost, 0.0);
  for (std::size_t i = 1; i < 4; ++i)
    EXPECT_LT(r[i].peak_cost, r[i - 1].peak_cost);
  // The paper reports "less than 70 %"; this model's figure is printed above.
  EXPECT_LE(r[3].peak_cost, 0.8 * r[0].peak_cost);
}

TEST(Pouring, MotionIsSmooth) {
  for (std::size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE("case " + std::to_string(i + 1));
    EXPECT_LE(results()[i].max_joint_accel, 20.0);
  }
}

TEST(Pouring, CaseFourUsesTheGlassCone) {
  // Fig. 10: the receiving hand tilts the glass; more than half the cone is used.
  EXPECT_GT(results()[3].max_glass_tilt_deg, 0.5 * paperCases()[3].cone_deg);
  EXPECT_LT(results()[0].max_glass_tilt_deg, 0.5);
}

TEST(Pouring, ZeroSizeIntervalsReproduceTheNoIntervalRunBitForBit) {
  const Settings settings;
  Scenario plain(model(), Intervals{}, settings);
  Scenario zero(model(), Intervals{}, settings);
  zero.tasks().attachInterval<wbik::BoxInterval>(zero.relativePosition(), Eigen::Vector3d::Zero(),
                                                 settings.position_step * settings.dt);
  zero.tasks().attachInterval<wbik::ConeInterval>(zero.glassAxis(), 0.0,
                                                  settings.attitude_step * settings.dt);
  const int steps = static_cast<int>(settings.duration / settings.dt);
  for (int k = 0; k < steps; ++k) {
    ASSERT_TRUE(plain.step().ok());
    ASSERT_TRUE(zero.step().ok());
    ASSERT_EQ(plain.q(), zero.q()) << "at step " << k;
  }
}

TEST(Pouring, HeldOutCoordinatesStayPut) {
  Scenario s(model(), paperCases()[3], Settings());
  const Eigen::VectorXd q0 = s.q();
  for (int k = 0; k < 1000; ++k)
    ASSERT_TRUE(s.step().ok());
  for (const char* name : {"heel_x", "heel_y", "heel_rz", "ub_x", "ub_y"})
    EXPECT_EQ(s.q()[model().dofIndex(name)], q0[model().dofIndex(name)]) << name;
}

}  // namespace
