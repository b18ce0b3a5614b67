#pragma once
// Every figure README.md and docs/pouring.md state about the pouring example, in one place.
// tests/test_pouring.cpp (PouringFigures.*) asserts each one with the margin written beside it;
// run times are not here (they are measured by the benchmarks, never by tests).
//
// The rule: when a change moves a figure beyond its margin, the figure here and the figure in the
// docs change together, in the same commit, and the commit message says why the number moved.
// Margins:
// - "band": two-sided, half a unit of the last digit the docs print, so the printed digits stay
//   true (a figure that improves is as stale as one that worsens);
// - "at most": measured value + 10 % (or half a unit of the printed digit, whichever is larger),
//   for figures whose claim is an upper bound (errors, accelerations);
// - "at least": measured value - 10 %, for figures whose claim is a lower bound (limit distance).

namespace wbik_test::pouring_figures {

struct CaseFigures {
  double peak_cost;              // band 0.00005 (docs print 4 decimals)
  double ratio_to_case1;         // band 0.0005 (3 decimals)
  double relpos_error_mm;        // at most
  double inclination_error_deg;  // at most
  double glass_axis_error_deg;   // at most
  double max_joint_accel;        // at most [rad/s^2]
  double max_glass_tilt_deg;     // band 0.05 (1 decimal): how much of the 15 deg cone is used
  double min_limit_distance;     // at least [rad or m], whole run, every coordinate
};

// docs/pouring.md, "Results" (the binary's table) and README.md, "The pouring example".
inline constexpr CaseFigures kCases[4] = {
    // peak    ratio  relpos  incl    glass    |qdd|  tilt  limit distance
    {1.2626, 1.000, 0.0024, 0.0453, 0.0000, 11.27, 0.0, 0.0075},   // l_shoulder_yaw at 5.42 s
    {0.8081, 0.640, 0.0020, 0.0598, 0.0000, 8.19, 15.0, 0.0500},   // ub_z in the start posture
    {0.7932, 0.628, 0.0006, 0.0752, 0.0000, 8.31, 15.0, 0.0500},   // ub_z in the start posture
    {0.6943, 0.550, 0.0000, 0.0255, 0.0000, 14.69, 15.0, 0.0500},  // ub_z in the start posture
};
inline constexpr double kPeakCostBand = 0.00005;
inline constexpr double kRatioBand = 0.0005;
inline constexpr double kTiltBand = 0.05;
inline constexpr double kUpperMargin = 1.10, kLowerMargin = 0.90;
inline constexpr double kPrintedErrorFloor = 0.00005;  // the table's 0.0000: 4 decimals

// README.md: "joint accelerations below 15 rad/s^2", every case (case 4 has 14.69: 2 % margin,
// the README's own figure).
inline constexpr double kReadmeMaxJointAccel = 15.0;
// README.md: "55 %"; docs/pouring.md: "55.0 %" of case 1 (the paper: "less than 70 %").
inline constexpr double kReadmeRatioPercent = 55.0, kReadmeRatioBand = 0.05;
// docs/pouring.md: "every case within 0.003 mm and 0.08 deg of its interval or reference".
inline constexpr double kDocsTrackingMm = 0.003, kDocsTrackingDeg = 0.08;

// docs/pouring.md: "the vertical interval is used entirely" in case 4 (the bottle opening reaches
// the box's lower edge, 160 mm above the glass opening), and in case 3 the horizontal box.
// Asserted at least 0.99 of the half-size (measured: 0.9991 ... 1.0000).
inline constexpr double kBoxFullyUsed = 0.99;

// docs/pouring.md, "Fig. 8": the glass opening's travel during pouring (t >= 1 s), x, y, z [mm]
// (band 0.5 mm, printed to 1 mm), and its height range [m] (band 0.0005 m, printed to 1 mm).
struct GlassPath {
  double travel_mm[3];
  double height_min, height_max;
};
inline constexpr GlassPath kCase1Glass{{78, 126, 37}, 0.821, 0.857};
inline constexpr GlassPath kCase4Glass{{55, 134, 53}, 0.774, 0.827};
inline constexpr double kTravelBandMm = 0.5, kHeightBand = 0.0005;

// docs/pouring.md, "Fig. 10": at the five phases (pouring starts, phi_ref = 90 deg up, end of the
// dwell, 90 deg back, the end), on the logged samples the figure is drawn from: case 4's glass
// tilt [deg] and how much lower case 4's glass is than case 1's [mm] (both band 0.05, 1 decimal).
inline constexpr double kCase4PhaseTiltDeg[5] = {6.2, 8.7, 15.0, 14.4, 6.9};
inline constexpr double kCase4PhaseLowerMm[5] = {22.5, 39.4, 46.4, 67.6, 26.6};
inline constexpr double kPhaseTiltBand = 0.05, kPhaseLowerBandMm = 0.05;

// docs/pouring.md, "Start and the phi trajectory": when phi_ref leaves 0, passes 90 deg, comes
// within 0.1 deg of 180 deg, starts back, passes 90 deg and comes within 0.1 deg of 0 [s], on the
// logged samples (band 0.005 s, printed to 0.01 s), and its fastest rate [deg/s] (band 0.05).
inline constexpr double kPhiEventTimes[6] = {1.00, 2.56, 4.52, 6.00, 7.56, 9.52};
inline constexpr double kPhiEventBand = 0.005;
inline constexpr double kPhiMaxRateDegS = 68.8, kPhiRateBand = 0.05;

// docs/pouring.md, "Sensitivity": `pouring --sensitivity`, case 4 / case 1 per variant, in the
// order of wbik::pouring::sensitivityVariants() (band 0.0005, 3 decimals).
inline constexpr double kSensitivityRatios[11] = {0.550, 0.632, 0.543, 0.533, 0.726, 0.696,
                                                  0.554, 0.550, 0.565, 0.549, 0.546};

// docs/pouring.md, "Your own intervals": `pouring --cone-deg 30 --xy-mm 20 --z-mm 40`, peak cost
// (band 0.00005), ratio (0.0005), max |qdd| (band 0.005, printed 22.80) and glass tilt (0.05).
inline constexpr double kWideConePeak = 0.6467, kWideConeRatio = 0.512;
inline constexpr double kWideConeAccel = 22.80, kWideConeAccelBand = 0.005, kWideConeTilt = 26.9;

}  // namespace wbik_test::pouring_figures
