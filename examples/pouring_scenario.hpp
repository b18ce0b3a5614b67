#pragma once
// The pouring example of Section V: ASIMO holds a glass in its right hand and a bottle in its left
// and pours. Shared by the `pouring` binary, the integration test and the benchmarks.
//
// Task vector (6-D): the bottle tip relative to the glass orifice in world coordinates (3, eq.
// 5-6), the bottle's inclination phi to the vertical (1, eq. 7; the task adds a second row only
// inside its pole zones) and the glass axis upright (2, eq. 8). The heel frame stays where it is
// and the upper body's x and y belong to the balance controller: all five are held out of the IK.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "wbik/intervals/box_interval.hpp"
#include "wbik/intervals/cone_interval.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model_builder.hpp"
#include "wbik/solver.hpp"
#include "wbik/task_set.hpp"
#include "wbik/tasks/attitude_1d_task.hpp"
#include "wbik/tasks/attitude_2d_task.hpp"
#include "wbik/tasks/relative_position_task.hpp"
#include "wbik/trajectory.hpp"
#include "wbik/trajectory_recorder.hpp"
#include "wbik/urdf.hpp"

namespace wbik::pouring {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

/// Interval half-sizes of one case; 0 is exact tracking of that part.
struct Intervals {
  double cone_deg = 0.0;  // glass axis (2-D attitude)
  double xy_mm = 0.0;     // bottle tip relative to the glass orifice, horizontally
  double z_mm = 0.0;      // ... and vertically
};

/// The paper's four cases.
inline std::array<Intervals, 4> paperCases() {
  return {{{0.0, 0.0, 0.0}, {15.0, 0.0, 0.0}, {15.0, 20.0, 0.0}, {15.0, 20.0, 40.0}}};
}

/// The model choices the headline number depends on (see docs/pouring.md). The defaults are the
/// ones of models/asimo21.urdf.
struct ModelChoices {
  double wrist_range = kPi;         // +- rad of both wrist rotations
  double shoulder_yaw_range = 2.0;  // +- rad of both shoulder yaws
  bool natural_zero_points = true;  // q0 = 0 where 0 lies inside the range, else mid-range
  double grip_from_base = 0.05;     // where the hand holds the 0.27 m bottle, from its base [m]
};

inline constexpr double kBottleLength = 0.27;

/// asimo21 with `choices` applied.
inline Model makeModel(const std::string& urdf_path, const ModelChoices& choices = {}) {
  ModelSpec spec = parseUrdfFile(urdf_path);
  for (JointSpec& j : spec.joints) {
    if (j.name == "l_wrist" || j.name == "r_wrist") {
      j.lower = -choices.wrist_range;
      j.upper = choices.wrist_range;
    } else if (j.name == "l_shoulder_yaw" || j.name == "r_shoulder_yaw") {
      j.lower = -choices.shoulder_yaw_range;
      j.upper = choices.shoulder_yaw_range;
    } else if (j.name == "bottle_tip_joint" || j.name == "bottle_base_joint") {
      // The bottle runs along the hand's x axis through the fist; its z axis points to the tip.
      const double along = j.name == "bottle_tip_joint" ? kBottleLength - choices.grip_from_base
                                                        : -choices.grip_from_base;
      j.origin.translation().x() = along;
    }
  }
  Model model = ModelBuilder(spec).build();
  if (!choices.natural_zero_points) return model;
  ModelBuilder builder(model);
  for (int i = 0; i < model.nq(); ++i) {
    const bool zero_inside = model.lowerLimits()[i] < 0.0 && 0.0 < model.upperLimits()[i];
    if (zero_inside) builder.setZeroPoint(model.dofNames()[static_cast<std::size_t>(i)], 0.0);
  }
  return builder.build();
}

struct Settings {
  double dt = 0.002;                // 500 Hz
  double duration = 10.0;           // s
  double settle_time = 1.0;         // the first second converges to the initial task
  double pour_time = 1.0;           // phi is driven to 180 deg from here ...
  double return_time = 6.0;         // ... and back to 0 from here
  double phi_time_constant = 0.12;  // of each of the 3 low-pass stages [s]
  double phi_max_speed = 1.2;       // [rad/s]
  double null_space_step = 2.0;     // alpha of eq. 2 [1/s]
  double position_step = 0.02;      // rate of eq. 10 [m^2/s]: alpha_pos = rate * dt
  double attitude_step = 0.4;       // rate of eq. 11 [rad^2/s]: alpha_att = rate * dt
  double slow_down_band = 0.25;     // fraction of each interval in which steps slow down
  double relative_height = 0.20;    // bottle tip above the glass orifice [m]
};

/// The standing posture of docs/model.md: upper arms hanging, elbows bent 90 deg, forearms turned
/// inwards, bottle and glass upright in front of the body 0.1 m apart. The first second of every
/// run pulls it onto the initial task (the bottle tip 0.2 m above the glass orifice).
inline Eigen::VectorXd standingPosture(const Model& model) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  q[model.dofIndex("l_shoulder_yaw")] = -0.56;
  q[model.dofIndex("r_shoulder_yaw")] = 0.56;
  q[model.dofIndex("l_elbow")] = -kPi / 2.0;
  q[model.dofIndex("r_elbow")] = -kPi / 2.0;
  return q;
}

/// Everything one run needs, built once; step() is the 1 kHz-style control step.
class Scenario {
 public:
  Scenario(const Model& model, const Intervals& intervals, const Settings& settings)
      : model_(model),
        data_(model),
        settings_(settings),
        intervals_(intervals),
        cost_(model),
        relative_(tasks_.add<RelativePositionTask>(model, "bottle_tip", "glass_orifice")),
        inclination_(tasks_.add<Attitude1DTask>(model, "bottle_tip", Eigen::Vector3d::UnitZ(),
                                                FrameAxis{}, inclinationOptions())),
        glass_(tasks_.add<Attitude2DTask>(model, "glass_orifice", Eigen::Vector3d::UnitZ(),
                                          glassOptions())),
        solver_(model, tasks_, &cost_, solverOptions(settings)),
        phi_(settings.phi_time_constant, settings.phi_max_speed, 0.0),
        q_(standingPosture(model)) {
    solver_.setHeldOut({"heel_x", "heel_y", "heel_rz", "ub_x", "ub_y"});
    relative_.setReference(Eigen::Vector3d(0.0, 0.0, settings.relative_height));
    inclination_.setReference(0.0);
    glass_.setReferenceAxis(Eigen::Vector3d::UnitZ());
    if (intervals.cone_deg > 0.0)
      cone_ = &tasks_.attachInterval<ConeInterval>(glass_, intervals.cone_deg * kDeg,
                                                   settings.attitude_step, settings.dt);
    if (intervals.xy_mm > 0.0 || intervals.z_mm > 0.0)
      box_ = &tasks_.attachInterval<BoxInterval>(relative_, glass_relative_box(intervals),
                                                 settings.position_step, settings.dt);
    if (cone_) cone_->setSlowDownBand(settings.slow_down_band);
    if (box_) box_->setSlowDownBand(settings.slow_down_band);
    forwardKinematics(model_, data_, q_);
  }
  Scenario(Model&&, const Intervals&, const Settings&) = delete;  // keeps a reference
  Scenario(const Scenario&) = delete;
  Scenario& operator=(const Scenario&) = delete;

  /// The inclination target at time t: 0, then 180 deg from pour_time, then 0 from return_time.
  double phiTarget(double t) const {
    return t >= settings_.pour_time && t < settings_.return_time ? kPi : 0.0;
  }

  /// One control step: advance the phi trajectory, set the references, solve, integrate. No heap
  /// allocation (tests/test_solver_allocation.cpp).
  SolverStatus step() {
    // The pouring direction is chosen when pouring starts, with the bottle upright: the settle
    // phase may have left a held tilt axis from the start posture's (arbitrary) tilt.
    if (time_ < settings_.pour_time && time_ + settings_.dt >= settings_.pour_time)
      inclination_.resetHeldAxis();
    const double phi_ref = std::min(kPi, std::max(0.0, phi_.step(phiTarget(time_), settings_.dt)));
    inclination_.setReference(phi_ref);
    const SolverStatus status = solver_.step(data_, q_, settings_.dt);
    time_ += settings_.dt;
    forwardKinematics(model_, data_, q_);
    return status;
  }

  const Model& model() const { return model_; }
  const Data& data() const { return data_; }
  const Eigen::VectorXd& q() const { return q_; }
  Eigen::VectorXd& q() { return q_; }
  double time() const { return time_; }
  double phiReference() const { return inclination_.reference()[0]; }
  double cost() const { return cost_.value(q_); }
  const Settings& settings() const { return settings_; }
  const Intervals& intervals() const { return intervals_; }
  RelativePositionTask& relativePosition() { return relative_; }
  Attitude1DTask& inclination() { return inclination_; }
  Attitude2DTask& glassAxis() { return glass_; }
  const BoxInterval* box() const { return box_; }
  BoxInterval* box() { return box_; }
  const ConeInterval* cone() const { return cone_; }
  ConeInterval* cone() { return cone_; }
  Solver& solver() { return solver_; }
  TaskSet& tasks() { return tasks_; }

  /// World quantities at the current q.
  Eigen::Vector3d point(const char* frame) const {
    return data_.frame_pose[static_cast<std::size_t>(model_.frameIndex(frame))].translation();
  }
  Eigen::Vector3d axis(const char* frame) const {
    return data_.frame_pose[static_cast<std::size_t>(model_.frameIndex(frame))].linear().col(2);
  }

 private:
  static Eigen::VectorXd glass_relative_box(const Intervals& i) {
    return Eigen::Vector3d(i.xy_mm, i.xy_mm, i.z_mm) * 1e-3;
  }
  Attitude1DOptions inclinationOptions() const {
    Attitude1DOptions o;
    // Upright, the bottle leaves the pole by turning about the left forearm's horizontal
    // direction: toward the glass, which is to its right.
    o.initial_tilt_axis = FrameAxis{"l_forearm", -Eigen::Vector3d::UnitZ()};
    return o;
  }
  static Attitude2DOptions glassOptions() {
    Attitude2DOptions o;
    o.fallback_axis = FrameAxis{"r_forearm", Eigen::Vector3d::UnitZ()};  // the paper's choice
    return o;
  }
  static SolverOptions solverOptions(const Settings& s) {
    SolverOptions o;
    o.null_space_step = s.null_space_step;
    return o;
  }

  const Model& model_;
  Data data_;
  Settings settings_;
  Intervals intervals_;
  JointLimitCost cost_;
  TaskSet tasks_;
  RelativePositionTask& relative_;
  Attitude1DTask& inclination_;
  Attitude2DTask& glass_;
  Solver solver_;
  LowPassTrajectory<3> phi_;
  Eigen::VectorXd q_;
  BoxInterval* box_ = nullptr;
  ConeInterval* cone_ = nullptr;
  double time_ = 0.0;
};

/// One logged instant of a run.
struct Sample {
  double t, phi_ref, phi, cost;
  Eigen::Vector3d glass, bottle, relative, displacement, glass_axis, bottle_axis;
  double cone_angle_deg;
  Eigen::VectorXd q;
  std::vector<Eigen::Vector3d> joint_origins;  // every elementary joint, for stick figures
};

/// What the paper's claims are checked against.
struct CaseResult {
  Intervals intervals;
  double peak_cost = 0.0;
  double peak_cost_time = 0.0;
  double max_relpos_error_mm = 0.0;        // outside the allowed box
  double max_inclination_error_deg = 0.0;  // phi against its reference
  double max_glass_axis_error_deg = 0.0;   // outside the allowed cone
  double max_interval_violation = 0.0;     // command outside its interval [mm or deg]
  int joint_limit_violations = 0;          // beyond a limit by 1e-9; q is clamped, so a guard only
  double min_limit_distance = std::numeric_limits<double>::infinity();  // [rad or m], whole run
  int closest_limit_coordinate = -1;  // where min_limit_distance was seen ...
  double closest_limit_time = 0.0;    // ... and when [s]
  double max_joint_accel = 0.0;       // |qddot| after the settle time [rad/s^2, m/s^2]
  double max_glass_tilt_deg = 0.0;    // how much of the cone was used
  // After the settle time: how long the coordinate pinned longest stayed within 1e-6 of a limit
  // (positions are clamped, so a pinned joint is never a limit violation) [s], and which one.
  double longest_time_on_a_limit = 0.0;
  int longest_on_a_limit_coordinate = -1;
  Eigen::Vector3d max_box_use = Eigen::Vector3d::Zero();      // max |x_disp_i| / half-size_i
  Eigen::Vector3d glass_travel_mm = Eigen::Vector3d::Zero();  // extent of the glass orifice's
  double glass_height_min = 0.0, glass_height_max = 0.0;      // path from pour_time on [m]
  int failed_steps = 0;
  bool finite = true;
};

inline double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

/// The channels of a pouring recording (-1: the case has no such interval).
struct RecordingChannels {
  int cost = -1, box = -1, cone = -1, phi_ref = -1, phi = -1;
};

/// Adds the pouring channels to a recorder that has none yet and reserves room for `samples`:
/// both task frames, the joint-limit cost, the box and cone the case has, and phi_ref and phi.
inline RecordingChannels prepareRecording(TrajectoryRecorder& recorder, const Intervals& intervals,
                                          int samples) {
  RecordingChannels c;
  recorder.addFrame("bottle_tip");
  recorder.addFrame("glass_orifice");
  c.cost = recorder.addCost("joint_limit");
  if (intervals.xy_mm > 0.0 || intervals.z_mm > 0.0) c.box = recorder.addBox("bottle_tip");
  if (intervals.cone_deg > 0.0) c.cone = recorder.addCone("glass_axis");
  c.phi_ref = recorder.addStatusValue("phi_ref");
  c.phi = recorder.addStatusValue("phi");
  recorder.reserve(samples);
  return c;
}

/// Runs one case; `log` (optional) receives a sample every `log_every` steps, and so does
/// `recording` (optional; a recorder without channels, which run() adds).
inline CaseResult run(const Model& model, const Intervals& intervals, const Settings& settings,
                      std::vector<Sample>* log = nullptr, int log_every = 10,
                      TrajectoryRecorder* recording = nullptr) {
  Scenario s(model, intervals, settings);
  CaseResult r;
  r.intervals = intervals;
  const Eigen::Vector3d box(intervals.xy_mm * 1e-3, intervals.xy_mm * 1e-3, intervals.z_mm * 1e-3);
  const int steps = static_cast<int>(std::lround(settings.duration / settings.dt));
  RecordingChannels channels;
  if (recording) channels = prepareRecording(*recording, intervals, steps / log_every + 1);
  Eigen::VectorXd q_prev = s.q(), q_prev2 = s.q();
  Eigen::Vector3d glass_low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d glass_high = -glass_low;
  std::vector<double> time_on_a_limit(static_cast<std::size_t>(model.nq()), 0.0);
  for (int k = 0; k < steps; ++k) {
    const SolverStatus status = s.step();
    if (!status.ok()) ++r.failed_steps;
    const Eigen::VectorXd& q = s.q();
    if (!q.allFinite()) {
      r.finite = false;
      break;
    }
    const double t = s.time();
    const bool settled = t > settings.settle_time;
    for (int i = 0; i < model.nq(); ++i) {
      if (q[i] < model.lowerLimits()[i] - 1e-9 || q[i] > model.upperLimits()[i] + 1e-9)
        ++r.joint_limit_violations;
      const double distance =
          std::min(q[i] - model.lowerLimits()[i], model.upperLimits()[i] - q[i]);
      if (distance < r.min_limit_distance)
        r.min_limit_distance = distance, r.closest_limit_coordinate = i, r.closest_limit_time = t;
      if (settled && distance <= 1e-6) {
        double& pinned = time_on_a_limit[static_cast<std::size_t>(i)];
        pinned += settings.dt;
        if (pinned > r.longest_time_on_a_limit)
          r.longest_time_on_a_limit = pinned, r.longest_on_a_limit_coordinate = i;
      }
    }
    if (settled && k >= 2) {
      const double acc =
          ((q - 2.0 * q_prev + q_prev2) / (settings.dt * settings.dt)).cwiseAbs().maxCoeff();
      r.max_joint_accel = std::max(r.max_joint_accel, acc);
    }
    q_prev2 = q_prev;
    q_prev = q;
    const double cost = s.cost();
    const Eigen::Vector3d relative = s.point("bottle_tip") - s.point("glass_orifice");
    const Eigen::Vector3d glass_axis = s.axis("glass_orifice");
    const double phi = angleBetween(s.axis("bottle_tip"), Eigen::Vector3d::UnitZ());
    const double tilt = angleBetween(glass_axis, Eigen::Vector3d::UnitZ());
    if (settled) {
      if (cost > r.peak_cost) r.peak_cost = cost, r.peak_cost_time = t;
      const Eigen::Vector3d excess =
          ((relative - s.relativePosition().reference()).cwiseAbs() - box).cwiseMax(0.0);
      r.max_relpos_error_mm = std::max(r.max_relpos_error_mm, 1e3 * excess.norm());
      r.max_inclination_error_deg =
          std::max(r.max_inclination_error_deg, std::abs(phi - s.phiReference()) / kDeg);
      r.max_glass_axis_error_deg =
          std::max(r.max_glass_axis_error_deg, std::max(0.0, tilt / kDeg - intervals.cone_deg));
      r.max_glass_tilt_deg = std::max(r.max_glass_tilt_deg, tilt / kDeg);
    }
    if (t >= settings.pour_time) {
      glass_low = glass_low.cwiseMin(s.point("glass_orifice"));
      glass_high = glass_high.cwiseMax(s.point("glass_orifice"));
    }
    if (const BoxInterval* b = s.box()) {
      const Eigen::Vector3d over = (b->displacement().cwiseAbs() - box).cwiseMax(0.0);
      r.max_interval_violation = std::max(r.max_interval_violation, 1e3 * over.maxCoeff());
      for (int i = 0; i < 3; ++i)
        if (box[i] > 0.0)
          r.max_box_use[i] = std::max(r.max_box_use[i], std::abs(b->displacement()[i]) / box[i]);
    }
    if (const ConeInterval* c = s.cone()) {
      r.max_interval_violation =
          std::max(r.max_interval_violation,
                   std::max(0.0, c->displacementAngle() / kDeg - intervals.cone_deg));
    }
    if (recording && k % log_every == 0 && recording->record(t, q, s.data(), status)) {
      const Eigen::Vector3d glass = s.point("glass_orifice");
      recording->setCost(channels.cost, cost);
      recording->setStatusValue(channels.phi_ref, s.phiReference());
      recording->setStatusValue(channels.phi, phi);
      if (const BoxInterval* b = s.box()) {
        // The box lies around the reference in world axes (the task's coordinates), centred on
        // the middle of [lower, upper].
        const Eigen::Vector3d reference = glass + s.relativePosition().reference();
        const Eigen::Vector3d lower = b->lowerLimits(), upper = b->upperLimits();
        recording->setBox(channels.box, reference + 0.5 * (lower + upper), 0.5 * (upper - lower),
                          Eigen::Quaterniond::Identity(), reference + b->displacement(),
                          s.point("bottle_tip"));
      }
      if (const ConeInterval* c = s.cone())
        recording->setCone(channels.cone, glass, c->referenceAxis(), c->maxAngle(),
                           c->commandAxis(), glass_axis);
    }
    if (log && k % log_every == 0) {
      Sample smp;
      smp.t = t;
      smp.phi_ref = s.phiReference();
      smp.phi = phi;
      smp.cost = cost;
      smp.glass = s.point("glass_orifice");
      smp.bottle = s.point("bottle_tip");
      smp.relative = relative;
      smp.displacement =
          s.box() ? Eigen::Vector3d(s.box()->displacement()) : Eigen::Vector3d::Zero();
      smp.glass_axis = glass_axis;
      smp.bottle_axis = s.axis("bottle_tip");
      smp.cone_angle_deg = s.cone() ? s.cone()->displacementAngle() / kDeg : 0.0;
      smp.q = q;
      for (const Eigen::Isometry3d& pose : s.data().joint_pose)
        smp.joint_origins.push_back(pose.translation());
      log->push_back(std::move(smp));
    }
  }
  if (glass_low.allFinite()) {
    r.glass_travel_mm = 1e3 * (glass_high - glass_low);
    r.glass_height_min = glass_low.z();
    r.glass_height_max = glass_high.z();
  }
  return r;
}

/// One row of `pouring --sensitivity`: a model choice or a setting changed from the defaults.
struct SensitivityVariant {
  std::string name;
  ModelChoices choices;
  Settings settings;
};

/// The variants of docs/pouring.md's sensitivity table, each one change away from `settings`.
inline std::vector<SensitivityVariant> sensitivityVariants(const Settings& settings = {}) {
  std::vector<SensitivityVariant> rows;
  const ModelChoices base;
  rows.push_back({"as built (see docs/pouring.md)", base, settings});
  auto with = [&](const std::string& name, auto change) {
    SensitivityVariant r{name, base, settings};
    change(r.choices, r.settings);
    rows.push_back(r);
  };
  with("wrist rotation +-1.6 rad", [](ModelChoices& c, Settings&) { c.wrist_range = 1.6; });
  with("shoulder yaw +-1.6 rad", [](ModelChoices& c, Settings&) { c.shoulder_yaw_range = 1.6; });
  with("shoulder yaw +-2.4 rad", [](ModelChoices& c, Settings&) { c.shoulder_yaw_range = 2.4; });
  with("zero points at mid-range",
       [](ModelChoices& c, Settings&) { c.natural_zero_points = false; });
  with("bottle held at its middle", [](ModelChoices& c, Settings&) { c.grip_from_base = 0.135; });
  with("null-space step x0.5", [](ModelChoices&, Settings& s) { s.null_space_step *= 0.5; });
  with("null-space step x2", [](ModelChoices&, Settings& s) { s.null_space_step *= 2.0; });
  with("interval steps x0.5", [](ModelChoices&, Settings& s) {
    s.position_step *= 0.5;
    s.attitude_step *= 0.5;
  });
  with("interval steps x2", [](ModelChoices&, Settings& s) {
    s.position_step *= 2.0;
    s.attitude_step *= 2.0;
  });
  with("no slow-down band", [](ModelChoices&, Settings& s) { s.slow_down_band = 0.0; });
  return rows;
}

/// Case 4's peak cost over case 1's on `urdf_path` with `variant` applied.
inline double caseFourRatio(const std::string& urdf_path, const SensitivityVariant& variant) {
  const Model model = makeModel(urdf_path, variant.choices);
  const auto cases = paperCases();
  return run(model, cases[3], variant.settings).peak_cost /
         run(model, cases[0], variant.settings).peak_cost;
}

}  // namespace wbik::pouring
