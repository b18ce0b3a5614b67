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
    {1.2626, 1.000, 0.0024, 0.0453, 0.0000, 10.83, 0.0, 0.0075},   // l_shoulder_yaw at 5.42 s
    {0.8067, 0.639, 0.0020, 0.0588, 0.0000, 7.97, 15.0, 0.0500},   // ub_z in the start posture
    {0.7927, 0.628, 0.0007, 0.0736, 0.0000, 8.27, 15.0, 0.0500},   // ub_z in the start posture
    {0.6945, 0.550, 0.0000, 0.0261, 0.0000, 14.69, 15.0, 0.0500},  // ub_z in the start posture
};
inline constexpr double kPeakCostBand = 0.00005;
inline constexpr double kRatioBand = 0.0005;
inline constexpr double kTiltBand = 0.05;
inline constexpr double kUpperMargin = 1.10, kLowerMargin = 0.90;
inline constexpr double kPrintedErrorFloor = 0.00005;  // the table's 0.0000: 4 decimals

// README.md: "joint accelerations below 15 rad/s^2", every case (case 4 has 14.69: 2 % margin,
// the README's own figure).
inline constexpr double kReadmeMaxJointAccel = 15.0;
// README.md: "55.0 %"; docs/pouring.md: "55.0 %" of case 1 (the paper: "less than 70 %").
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
inline constexpr GlassPath kCase4Glass{{52, 133, 53}, 0.774, 0.827};
inline constexpr double kTravelBandMm = 0.5, kHeightBand = 0.0005;

// docs/pouring.md, "Fig. 10": at the five phases (pouring starts, phi_ref = 90 deg up, end of the
// dwell, 90 deg back, the end), on the logged samples the figure is drawn from: case 4's glass
// tilt [deg] and how much lower case 4's glass is than case 1's [mm] (both band 0.05, 1 decimal).
inline constexpr double kCase4PhaseTiltDeg[5] = {6.1, 8.7, 15.0, 14.4, 6.8};
inline constexpr double kCase4PhaseLowerMm[5] = {23.6, 39.8, 46.6, 68.0, 26.6};
inline constexpr double kPhaseTiltBand = 0.05, kPhaseLowerBandMm = 0.05;

// docs/pouring.md, "Start and the phi trajectory": when phi_ref leaves 0, passes 90 deg, comes
// within 0.1 deg of 180 deg, starts back, passes 90 deg and comes within 0.1 deg of 0 [s], on the
// logged samples (band 0.005 s, printed to 0.01 s), and its fastest rate [deg/s] (band 0.05).
inline constexpr double kPhiEventTimes[6] = {1.00, 2.56, 4.52, 6.00, 7.56, 9.52};
inline constexpr double kPhiEventBand = 0.005;
inline constexpr double kPhiMaxRateDegS = 68.8, kPhiRateBand = 0.05;

// docs/pouring.md, "Sensitivity": `pouring --sensitivity`, case 4 / case 1 per variant, in the
// order of wbik::pouring::sensitivityVariants() (band 0.0005, 3 decimals).
inline constexpr double kSensitivityRatios[11] = {0.550, 0.633, 0.489, 0.533, 0.725, 0.573,
                                                  0.554, 0.550, 0.566, 0.550, 0.546};

// docs/pouring.md, "Sensitivity", the table measured with wbik::pouring::run: the 11 variants of
// sensitivityVariants(), then "all four human-like", dt = 1 ms and dt = 5 ms. Peaks band 0.0005
// (3 decimals); errors and accelerations two-sided within 10 % (or half a unit of the last
// printed digit, whichever is larger: the claims here are that a case tracks or that it fails);
// times on a limit band 0.005 s (0 for "never").
struct SensitivityFigures {
  double case1_peak, case4_peak;
  double case1_relpos_mm, case1_incl_deg;
  double case1_accel, case4_accel;
  double case1_on_limit_s;
  const char* case1_on_limit;  // the coordinate, or "" for never
};
inline constexpr SensitivityFigures kSensitivityTable[14] = {
    // case 1  case 4  relpos  incl   |qdd| 1  |qdd| 4  on a limit
    {1.263, 0.694, 0.002, 0.05, 10.8, 14.7, 0.0, ""},                 // as built
    {1.279, 0.810, 0.002, 0.05, 49.4, 21.0, 1.81, "l_shoulder_yaw"},  // wrist +-1.6
    {1.834, 0.896, 0.003, 0.09, 581, 126, 2.56, "l_shoulder_yaw"},    // shoulder yaw +-1.6
    {1.092, 0.582, 0.0025, 0.04, 11.7, 18.6, 0.0, ""},                // shoulder yaw +-2.4
    {1.723, 1.250, 0.0015, 0.01, 6.6, 19.0, 0.0, ""},                 // mid-range zero points
    {1.050, 0.601, 0.026, 0.89, 2125, 17.1, 0.0, ""},                 // bottle at its middle
    {1.263, 0.699, 0.002, 0.05, 9.6, 14.3, 0.0, ""},                  // null-space step x0.5
    {1.263, 0.695, 0.003, 0.08, 19.0, 17.5, 0.0, ""},                 // null-space step x2
    {1.263, 0.714, 0.002, 0.05, 10.8, 18.9, 0.0, ""},                 // interval steps x0.5
    {1.263, 0.694, 0.002, 0.05, 10.8, 10.0, 0.0, ""},                 // interval steps x2
    {1.263, 0.690, 0.002, 0.05, 10.8, 62.6, 0.0, ""},                 // no slow-down band
    {1.860, 1.571, 0.002, 0.38, 56.5, 21.7, 1.79, "l_shoulder_yaw"},  // all four human-like
    {1.263, 0.694, 0.0006, 0.02, 10.3, 14.4, 0.0, ""},                // dt = 1 ms
    {1.263, 0.695, 0.015, 0.11, 16.9, 15.5, 0.0, ""},                 // dt = 5 ms
};
// The ratio of the three rows beyond `pouring --sensitivity` (band 0.0005): all four human-like,
// dt = 1 ms, dt = 5 ms ("dt 1 ms, 2 ms and 5 ms give the same 0.550").
inline constexpr double kExtraSensitivityRatios[3] = {0.845, 0.550, 0.550};
inline constexpr double kSensitivityPeakBand = 0.0005, kSensitivityBand = 0.10;
inline constexpr double kOnLimitBand = 0.005;
// The same table: with shoulder yaw +-1.6 rad case 4 is pinned too, 2.07 s; with the bottle held
// at its middle case 1's peak is at t = 1.00 s, right after the settling second.
inline constexpr double kShoulderYawCase4OnLimitS = 2.07, kMiddleGripPeakTime = 1.00;

// docs/pouring.md, "Fig. 9", case 1 on the logged samples: the cost stays above 1.25 from 4.4 s
// to 6.1 s (band 0.05 s, 1 decimal); in the first second the cost spikes at 0.10 s, and from 0.04 s
// on the relative position stays within 1 mm of its reference (both band 0.005 s).
inline constexpr double kPlateauCost = 1.25, kPlateauFrom = 4.4, kPlateauTo = 6.1;
inline constexpr double kPlateauBand = 0.05;
inline constexpr double kSpikeTime = 0.10, kSpikeBand = 0.005;
inline constexpr double kReachedWithinMm = 1.0, kReachedTime = 0.04;

// docs/model.md, "Standing posture": the frames in the start posture (fk_demo's table, band
// 0.0005, printed to 0.001); with docs/pouring.md: the bottle tip starts 102.5 mm to the
// left of the glass orifice and 155 mm above it (band 0.05 mm, 1 decimal), that is 45 mm lower
// than the 200 mm the task asks.
struct StartFrame {
  const char* name;
  double position[3], z_axis[3];
};
inline constexpr StartFrame kStartFrames[4] = {
    {"l_hand_ref", {0.297, 0.051, 0.790}, {-0.847, 0.531, 0.0}},
    {"r_hand_ref", {0.297, -0.051, 0.790}, {-0.847, -0.531, 0.0}},
    {"bottle_tip", {0.297, 0.051, 1.010}, {0.0, 0.0, 1.0}},
    {"glass_orifice", {0.297, -0.051, 0.855}, {0.0, 0.0, 1.0}},
};
inline constexpr double kStartFrameBand = 0.0005;  // [m] and for the unit axes
inline constexpr double kStartSidewaysMm = 102.5, kStartAboveMm = 155.0, kStartBandMm = 0.05;

// docs/pouring.md, "Your own intervals": `pouring --cone-deg 30 --xy-mm 20 --z-mm 40`, peak cost
// (band 0.00005), ratio (0.0005), max |qdd| (band 0.005, printed 23.05) and glass tilt (0.05).
inline constexpr double kWideConePeak = 0.6468, kWideConeRatio = 0.512;
inline constexpr double kWideConeAccel = 23.05, kWideConeAccelBand = 0.005, kWideConeTilt = 26.9;

}  // namespace wbik_test::pouring_figures
