// Integration test: the pouring scenario of Section V, run in-process. PouringFigures.* asserts
// every figure that README.md and docs/pouring.md state about it, each from the one table in
// support/pouring_figures.hpp (read its rule before changing a number).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <iterator>
#include <string>
#include <vector>

#include "pouring_scenario.hpp"
#include "support/pouring_figures.hpp"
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

// ---- PouringFigures: every figure of README.md and docs/pouring.md, from
// support/pouring_figures.hpp

namespace figures = wbik_test::pouring_figures;

/// At most the printed figure + 10 %, or half a unit of its last printed digit when larger.
double upperBound(double figure) {
  return std::max(figure * figures::kUpperMargin, figures::kPrintedErrorFloor);
}

TEST(PouringFigures, EveryCaseRunsCleanly) {
  for (std::size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE("case " + std::to_string(i + 1));
    EXPECT_TRUE(results()[i].finite);
    EXPECT_EQ(results()[i].failed_steps, 0);
    EXPECT_EQ(results()[i].max_interval_violation, 0.0);
  }
}

TEST(PouringFigures, PeakCostsAndRatiosAsPrinted) {
  const auto& r = results();
  for (std::size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE("case " + std::to_string(i + 1));
    std::printf("case %zu: peak cost %.6f at t = %.3f s, ratio to case 1 %.6f\n", i + 1,
                r[i].peak_cost, r[i].peak_cost_time, r[i].peak_cost / r[0].peak_cost);
    EXPECT_NEAR(r[i].peak_cost, figures::kCases[i].peak_cost, figures::kPeakCostBand);
    EXPECT_NEAR(r[i].peak_cost / r[0].peak_cost, figures::kCases[i].ratio_to_case1,
                figures::kRatioBand);
  }
  // README.md and docs/pouring.md: case 4 at 55 % (55.0 %) of case 1.
  EXPECT_NEAR(100.0 * r[3].peak_cost / r[0].peak_cost, figures::kReadmeRatioPercent,
              figures::kReadmeRatioBand);
}

TEST(PouringFigures, PeakCostFallsFromCaseToCase) {
  const auto& r = results();
  for (std::size_t i = 1; i < 4; ++i)
    EXPECT_LT(r[i].peak_cost, r[i - 1].peak_cost) << "case " << i + 1;
}

TEST(PouringFigures, EveryTaskIsTrackedInsideItsInterval) {
  for (std::size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE("case " + std::to_string(i + 1));
    const CaseResult& r = results()[i];
    const figures::CaseFigures& f = figures::kCases[i];
    EXPECT_LE(r.max_relpos_error_mm, upperBound(f.relpos_error_mm));
    EXPECT_LE(r.max_inclination_error_deg, upperBound(f.inclination_error_deg));
    EXPECT_LE(r.max_glass_axis_error_deg, upperBound(f.glass_axis_error_deg));
    // docs/pouring.md: "every case within 0.003 mm and 0.08 deg".
    EXPECT_LE(r.max_relpos_error_mm, figures::kDocsTrackingMm);
    EXPECT_LE(r.max_inclination_error_deg, figures::kDocsTrackingDeg);
    EXPECT_LE(r.max_glass_axis_error_deg, figures::kDocsTrackingDeg);
  }
}

TEST(PouringFigures, NoJointOnALimit) {
  for (std::size_t i = 0; i < 4; ++i) {
    const CaseResult& r = results()[i];
    ASSERT_GE(r.closest_limit_coordinate, 0);
    EXPECT_GE(r.min_limit_distance, figures::kCases[i].min_limit_distance * figures::kLowerMargin)
        << "case " << i + 1 << ": "
        << model().dofNames()[static_cast<std::size_t>(r.closest_limit_coordinate)]
        << " at t = " << r.closest_limit_time << " s";
  }
}

TEST(PouringFigures, JointAccelerationsStayBelowTheStatedBounds) {
  for (std::size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE("case " + std::to_string(i + 1));
    EXPECT_LE(results()[i].max_joint_accel, upperBound(figures::kCases[i].max_joint_accel));
    EXPECT_LT(results()[i].max_joint_accel, figures::kReadmeMaxJointAccel);
  }
}

TEST(PouringFigures, TheConeAndTheBoxAreUsedAsStated) {
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_NEAR(results()[i].max_glass_tilt_deg, figures::kCases[i].max_glass_tilt_deg,
                figures::kTiltBand)
        << "case " << i + 1;
  const CaseResult& three = results()[2];
  const CaseResult& four = results()[3];
  EXPECT_GE(three.max_box_use.head<2>().minCoeff(), figures::kBoxFullyUsed);
  EXPECT_GE(four.max_box_use.minCoeff(), figures::kBoxFullyUsed);
  EXPECT_EQ(results()[1].max_box_use, Eigen::Vector3d::Zero());
}

void expectGlassPath(const CaseResult& r, const figures::GlassPath& expected) {
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(r.glass_travel_mm[k], expected.travel_mm[k], figures::kTravelBandMm)
        << "axis " << k;
  EXPECT_NEAR(r.glass_height_min, expected.height_min, figures::kHeightBand);
  EXPECT_NEAR(r.glass_height_max, expected.height_max, figures::kHeightBand);
}

TEST(PouringFigures, GlassPathOfFigure8) {
  {
    SCOPED_TRACE("case 1");
    expectGlassPath(results()[0], figures::kCase1Glass);
  }
  {
    SCOPED_TRACE("case 4");
    expectGlassPath(results()[3], figures::kCase4Glass);
  }
}

/// The logged samples of a case, as `pouring --csv` writes them.
std::vector<Sample> logOf(std::size_t index) {
  std::vector<Sample> log;
  run(model(), paperCases()[index], Settings(), &log);
  return log;
}

/// The five phases of Figs. 8 and 10 on the logged phi reference, as scripts/plot_pouring.py finds
/// them: pouring starts, 90 deg up, the end of the dwell, 90 deg back, the end.
std::array<std::size_t, 5> phases(const std::vector<Sample>& log) {
  std::size_t rising = 0;
  while (log[rising].phi_ref <= 0.0)
    ++rising;
  std::size_t up = rising;
  while (log[up].phi_ref < 90.0 * kDeg)
    ++up;
  std::size_t dwell_end = up;
  while (!(log[dwell_end + 1].phi_ref < log[dwell_end].phi_ref))
    ++dwell_end;
  std::size_t down = dwell_end;
  while (log[down].phi_ref > 90.0 * kDeg)
    ++down;
  return {rising - 1, up, dwell_end, down, log.size() - 1};
}

TEST(PouringFigures, GlassTiltAndHeightAtThePhasesOfFigure10) {
  const std::vector<Sample> one = logOf(0), four = logOf(3);
  ASSERT_EQ(one.size(), four.size());
  const auto at = phases(one);
  for (std::size_t p = 0; p < 5; ++p) {
    const std::size_t i = at[p];
    SCOPED_TRACE("phase at t = " + std::to_string(four[i].t));
    EXPECT_NEAR(angleBetween(four[i].glass_axis, Eigen::Vector3d::UnitZ()) / kDeg,
                figures::kCase4PhaseTiltDeg[p], figures::kPhaseTiltBand);
    std::printf("phase %zu, t = %.3f s: case 4 glass tilt %.3f deg, %.3f mm below case 1\n", p,
                four[i].t, angleBetween(four[i].glass_axis, Eigen::Vector3d::UnitZ()) / kDeg,
                1e3 * (one[i].glass.z() - four[i].glass.z()));
    EXPECT_NEAR(1e3 * (one[i].glass.z() - four[i].glass.z()), figures::kCase4PhaseLowerMm[p],
                figures::kPhaseLowerBandMm);
  }
}

TEST(PouringFigures, PhiReferenceEvents) {
  const std::vector<Sample> log = logOf(0);
  auto first = [&](std::size_t from, auto holds) {
    for (std::size_t i = from; i < log.size(); ++i)
      if (holds(log[i])) return i;
    ADD_FAILURE() << "event not found";
    return log.size() - 1;
  };
  const std::size_t leaves = first(0, [](const Sample& s) { return s.phi_ref > 0.0; });
  const std::size_t up = first(leaves, [](const Sample& s) { return s.phi_ref >= 90.0 * kDeg; });
  const std::size_t top =
      first(up, [](const Sample& s) { return s.phi_ref >= (180.0 - 0.1) * kDeg; });
  std::size_t back = top;  // the last sample of the dwell
  while (back + 1 < log.size() && !(log[back + 1].phi_ref < log[back].phi_ref))
    ++back;
  const std::size_t down = first(back, [](const Sample& s) { return s.phi_ref <= 90.0 * kDeg; });
  const std::size_t rest = first(down, [](const Sample& s) { return s.phi_ref <= 0.1 * kDeg; });
  const std::size_t events[6] = {leaves, up, top, back, down, rest};
  for (int e = 0; e < 6; ++e)
    EXPECT_NEAR(log[events[e]].t, figures::kPhiEventTimes[e], figures::kPhiEventBand)
        << "event " << e;
  double fastest = 0.0;
  for (std::size_t i = 1; i < log.size(); ++i)
    fastest = std::max(
        fastest, std::abs(log[i].phi_ref - log[i - 1].phi_ref) / (log[i].t - log[i - 1].t) / kDeg);
  EXPECT_NEAR(fastest, figures::kPhiMaxRateDegS, figures::kPhiRateBand);
}

/// The runs of docs/pouring.md's sensitivity table: sensitivityVariants() (the rows of
/// `pouring --sensitivity`), then the three rows measured only with `run`.
struct SensitivityRun {
  std::string name;
  CaseResult one, four;
  std::vector<std::string> names;
};

const std::vector<SensitivityRun>& sensitivityRuns() {
  static const std::vector<SensitivityRun> runs = [] {
    std::vector<SensitivityVariant> variants = sensitivityVariants();
    SensitivityVariant human{"all four human-like", ModelChoices(), Settings()};
    human.choices.wrist_range = 1.6;
    human.choices.shoulder_yaw_range = 1.6;
    human.choices.natural_zero_points = false;
    human.choices.grip_from_base = 0.135;
    variants.push_back(human);
    for (const double dt : {0.001, 0.005}) {
      SensitivityVariant v{"dt = " + std::to_string(dt), ModelChoices(), Settings()};
      v.settings.dt = dt;
      variants.push_back(v);
    }
    std::vector<SensitivityRun> out;
    for (const SensitivityVariant& v : variants) {
      const wbik::Model m = makeModel(wbik_test::modelPath("asimo21.urdf"), v.choices);
      const auto cases = paperCases();
      out.push_back(
          {v.name, run(m, cases[0], v.settings), run(m, cases[3], v.settings), m.dofNames()});
    }
    return out;
  }();
  return runs;
}

TEST(PouringFigures, SensitivityRatios) {
  const auto& runs = sensitivityRuns();
  ASSERT_EQ(sensitivityVariants().size(), std::size(figures::kSensitivityRatios));
  for (std::size_t i = 0; i < std::size(figures::kSensitivityRatios); ++i)
    EXPECT_NEAR(runs[i].four.peak_cost / runs[i].one.peak_cost, figures::kSensitivityRatios[i],
                figures::kRatioBand)
        << runs[i].name;
  ASSERT_EQ(runs.size(),
            std::size(figures::kSensitivityRatios) + std::size(figures::kExtraSensitivityRatios));
  for (std::size_t k = 0; k < std::size(figures::kExtraSensitivityRatios); ++k) {
    const SensitivityRun& r = runs[std::size(figures::kSensitivityRatios) + k];
    EXPECT_NEAR(r.four.peak_cost / r.one.peak_cost, figures::kExtraSensitivityRatios[k],
                figures::kRatioBand)
        << r.name;
  }
}

/// Two-sided: within 10 % of the printed figure, or half a unit of its last printed digit.
void expectAbout(double measured, double figure, double half_digit, const char* what) {
  EXPECT_NEAR(measured, figure, std::max(figures::kSensitivityBand * figure, half_digit)) << what;
}

TEST(PouringFigures, SensitivityTable) {
  const auto& runs = sensitivityRuns();
  ASSERT_EQ(runs.size(), std::size(figures::kSensitivityTable));
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const SensitivityRun& r = runs[i];
    const figures::SensitivityFigures& f = figures::kSensitivityTable[i];
    SCOPED_TRACE(r.name);
    const std::string pinned =
        r.one.longest_on_a_limit_coordinate < 0
            ? std::string()
            : r.names[static_cast<std::size_t>(r.one.longest_on_a_limit_coordinate)];
    std::printf(
        "%-32s %.4f %.4f %.4f | %.4f mm %.4f deg | %.2f / %.2f | %.3f s %s | case 4 %.3f "
        "s, case 1 peak at %.3f s\n",
        r.name.c_str(), r.one.peak_cost, r.four.peak_cost, r.four.peak_cost / r.one.peak_cost,
        r.one.max_relpos_error_mm, r.one.max_inclination_error_deg, r.one.max_joint_accel,
        r.four.max_joint_accel, r.one.longest_time_on_a_limit, pinned.c_str(),
        r.four.longest_time_on_a_limit, r.one.peak_cost_time);
    EXPECT_NEAR(r.one.peak_cost, f.case1_peak, figures::kSensitivityPeakBand);
    EXPECT_NEAR(r.four.peak_cost, f.case4_peak, figures::kSensitivityPeakBand);
    expectAbout(r.one.max_relpos_error_mm, f.case1_relpos_mm, 0.0005, "case 1 relpos err");
    expectAbout(r.one.max_inclination_error_deg, f.case1_incl_deg, 0.005, "case 1 incl err");
    expectAbout(r.one.max_joint_accel, f.case1_accel, 0.05, "case 1 max |qdd|");
    expectAbout(r.four.max_joint_accel, f.case4_accel, 0.05, "case 4 max |qdd|");
    EXPECT_NEAR(r.one.longest_time_on_a_limit, f.case1_on_limit_s, figures::kOnLimitBand);
    EXPECT_EQ(pinned, f.case1_on_limit);
  }
  EXPECT_NEAR(runs[2].four.longest_time_on_a_limit, figures::kShoulderYawCase4OnLimitS,
              figures::kOnLimitBand);
  EXPECT_NEAR(runs[5].one.peak_cost_time, figures::kMiddleGripPeakTime, figures::kOnLimitBand);
}

TEST(PouringFigures, CostPlateauAndSettlingOfFigure9) {
  const std::vector<Sample> log = logOf(0);
  std::size_t from = log.size(), to = 0;
  for (std::size_t i = 0; i < log.size(); ++i)
    if (log[i].t > Settings().settle_time && log[i].cost > figures::kPlateauCost)
      from = std::min(from, i), to = i;
  ASSERT_LT(from, log.size());
  for (std::size_t i = from; i <= to; ++i)
    EXPECT_GT(log[i].cost, figures::kPlateauCost) << "a dip in the plateau at t = " << log[i].t;
  std::printf("case 1 above %.2f from %.3f s to %.3f s\n", figures::kPlateauCost, log[from].t,
              log[to].t);
  EXPECT_NEAR(log[from].t, figures::kPlateauFrom, figures::kPlateauBand);
  EXPECT_NEAR(log[to].t, figures::kPlateauTo, figures::kPlateauBand);

  // The first second, on the logged samples Fig. 9 draws.
  std::size_t spike = 0, reached = log.size();
  for (std::size_t i = 0; i < log.size() && log[i].t <= Settings().settle_time; ++i) {
    if (log[i].cost > log[spike].cost) spike = i;
    const double off_mm = 1e3 * (log[i].relative - Eigen::Vector3d(0, 0, 0.2)).norm();
    if (off_mm > figures::kReachedWithinMm)
      reached = log.size();
    else if (reached == log.size())
      reached = i;
  }
  ASSERT_LT(reached, log.size()) << "not within 1 mm by the end of the first second";
  std::printf("first second: spike at %.3f s, within 1 mm from %.3f s\n", log[spike].t,
              log[reached].t);
  EXPECT_NEAR(log[spike].t, figures::kSpikeTime, figures::kSpikeBand);
  EXPECT_NEAR(log[reached].t, figures::kReachedTime, figures::kSpikeBand);
}

TEST(PouringFigures, StartPostureOffsetOfTheModelDocs) {
  Scenario s(model(), paperCases()[0], Settings());
  const Eigen::Vector3d offset = 1e3 * (s.point("bottle_tip") - s.point("glass_orifice"));
  std::printf("start: bottle tip %.3f mm sideways, %.3f mm above the glass orifice\n",
              offset.head<2>().norm(), offset.z());
  EXPECT_NEAR(offset.head<2>().norm(), figures::kStartSidewaysMm, figures::kStartBandMm);
  EXPECT_GT(offset.y(), 0.0) << "to the left (+y)";
  EXPECT_NEAR(offset.z(), figures::kStartAboveMm, figures::kStartBandMm);
  // docs/model.md, "Standing posture": fk_demo's table, positions and axes printed to 0.001.
  for (const figures::StartFrame& f : figures::kStartFrames) {
    SCOPED_TRACE(f.name);
    EXPECT_LT((s.point(f.name) - Eigen::Vector3d(f.position[0], f.position[1], f.position[2]))
                  .cwiseAbs()
                  .maxCoeff(),
              figures::kStartFrameBand);
    EXPECT_LT((s.axis(f.name) - Eigen::Vector3d(f.z_axis[0], f.z_axis[1], f.z_axis[2]))
                  .cwiseAbs()
                  .maxCoeff(),
              figures::kStartFrameBand);
  }
}

TEST(PouringFigures, AWiderConeAsInYourOwnIntervals) {
  const CaseResult r = run(model(), Intervals{30.0, 20.0, 40.0}, Settings());
  EXPECT_NEAR(r.peak_cost, figures::kWideConePeak, figures::kPeakCostBand);
  EXPECT_NEAR(r.peak_cost / results()[0].peak_cost, figures::kWideConeRatio, figures::kRatioBand);
  EXPECT_NEAR(r.max_joint_accel, figures::kWideConeAccel, figures::kWideConeAccelBand);
  EXPECT_NEAR(r.max_glass_tilt_deg, figures::kWideConeTilt, figures::kTiltBand);
}

TEST(Pouring, AnAsymmetricBoxIsUsedDownToItsLowerEdgeAndNotBeyondItsUpperOne) {
  // Case 4 with the vertical interval made one-sided: 40 mm down, 5 mm up. Its run uses the lower
  // edge (docs/pouring.md), so a lower bound taken from the upper one would show here.
  Scenario s(model(), paperCases()[3], Settings());
  ASSERT_NE(s.box(), nullptr);
  s.box()->setLimits(Eigen::Vector3d(-0.02, -0.02, -0.04), Eigen::Vector3d(0.02, 0.02, 0.005));
  double lowest = 0.0, highest = 0.0, peak = 0.0;
  const int steps = static_cast<int>(std::lround(Settings().duration / Settings().dt));
  for (int k = 0; k < steps; ++k) {
    ASSERT_TRUE(s.step().ok());
    lowest = std::min(lowest, s.box()->displacement()[2]);
    highest = std::max(highest, s.box()->displacement()[2]);
    if (s.time() > Settings().settle_time) peak = std::max(peak, s.cost());
  }
  EXPECT_LE(lowest, -0.04 * figures::kBoxFullyUsed);
  EXPECT_GE(lowest, -0.04);
  EXPECT_LE(highest, 0.005);
  EXPECT_LT(peak, results()[2].peak_cost);  // the vertical interval still lowers the cost
}

TEST(Pouring, CaseOneLeavesTheGlassUpright) {
  // Fig. 10: without a cone the receiving hand keeps the glass upright.
  EXPECT_LT(results()[0].max_glass_tilt_deg, 0.05);
}

TEST(Pouring, ZeroSizeIntervalsReproduceTheNoIntervalRunBitForBit) {
  const Settings settings;
  Scenario plain(model(), Intervals{}, settings);
  Scenario zero(model(), Intervals{}, settings);
  zero.tasks().attachInterval<wbik::BoxInterval>(zero.relativePosition(), Eigen::Vector3d::Zero(),
                                                 settings.position_step, settings.dt);
  zero.tasks().attachInterval<wbik::ConeInterval>(zero.glassAxis(), 0.0, settings.attitude_step,
                                                  settings.dt);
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
