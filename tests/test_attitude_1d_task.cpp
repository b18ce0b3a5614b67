// Attitude1DTask (eq. 7): Jacobians against finite differences of the angles themselves, the pole
// zones, closed loops through 0 and 180 degrees, and allocation-free evaluation. This binary also
// counts the allocations of Attitude2DTask (the counter may be included in one file only).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "support/allocation_counter.hpp"
#include "support/test_support.hpp"
#include "wbik/errors.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model_builder.hpp"
#include "wbik/task_set.hpp"
#include "wbik/tasks/attitude_1d_task.hpp"
#include "wbik/tasks/attitude_2d_task.hpp"
#include "wbik/urdf.hpp"

#include "support/arm_model.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

wbik::Model wristArm() {
  return wbik_test::wristArm("bottle");
}

Eigen::Matrix3d frameRotation(const wbik::Model& model, const Eigen::VectorXd& q, int frame) {
  if (frame < 0) return Eigen::Matrix3d::Identity();
  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  return data.frame_pose[static_cast<std::size_t>(frame)].linear();
}

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

/// A unit vector orthogonal to `v`, uniformly random around it.
Eigen::Vector3d randomPerpendicular(const Eigen::Vector3d& v, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d r(n(rng), n(rng), n(rng));
  r -= r.dot(v) * v;
  return r.normalized();
}

/// Task velocity -> joint velocity, as a solver with row softness does it (the test's own small
/// loop): qdot = z + J^T (J J^T + diag(s_i (J J^T)_ii) + lambda I)^-1 (xdot - J z), z being a
/// null-space motion. Columns not in `columns` are frozen.
Eigen::VectorXd ikVelocity(Eigen::MatrixXd J, const Eigen::VectorXd& xdot,
                           const Eigen::VectorXd& softness, Eigen::VectorXd z,
                           const std::vector<int>& columns = {}) {
  if (!columns.empty()) {
    Eigen::VectorXd keep = Eigen::VectorXd::Zero(J.cols());
    for (int c : columns)
      keep[c] = 1.0;
    J = J * keep.asDiagonal();
    z = z.cwiseProduct(keep);
  }
  Eigen::MatrixXd A = J * J.transpose();
  for (Eigen::Index r = 0; r < A.rows(); ++r)
    A(r, r) += softness[r] * std::max(A(r, r), 1e-12) + 1e-10;
  return z + J.transpose() * A.ldlt().solve(xdot - J * z);
}

/// phi, psi and chi of the class comment, from scratch: a = R_f a_b, e = R_r e_r, h = R_r h_r.
Eigen::Vector3d anglesFromScratch(const wbik::Model& model, const Eigen::VectorXd& q, int frame,
                                  const Eigen::Vector3d& body_axis, int reference_frame,
                                  const Eigen::Vector3d& e_local, const Eigen::Vector3d& h_local) {
  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  const Eigen::Vector3d a = data.frame_pose[static_cast<std::size_t>(frame)].linear() * body_axis;
  Eigen::Matrix3d R_r = Eigen::Matrix3d::Identity();
  if (reference_frame >= 0)
    R_r = data.frame_pose[static_cast<std::size_t>(reference_frame)].linear();
  const Eigen::Vector3d e = R_r * e_local, h = R_r * h_local;
  const Eigen::Vector3d u = h.cross(e);
  return Eigen::Vector3d(angleBetween(a, e), std::atan2(a.dot(u), a.dot(e)), std::asin(a.dot(h)));
}

struct Evaluation {
  Eigen::MatrixXd J;
  Eigen::VectorXd error, softness;
};

Evaluation evaluate(wbik::Attitude1DTask& task, const wbik::Model& model,
                    const Eigen::VectorXd& q) {
  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  Evaluation ev{Eigen::MatrixXd::Zero(2, model.nv()), Eigen::VectorXd::Zero(2),
                Eigen::VectorXd::Zero(2)};
  task.resetCommand();
  task.update(model, data, ev.J);
  task.error(ev.error);
  task.rowSoftness(ev.softness);
  return ev;
}

Eigen::VectorXd scalar(double v) {
  return Eigen::VectorXd::Constant(1, v);
}

/// Where the reference direction lives in one variant of the Jacobian tests.
struct Variant {
  std::string name;
  std::string frame;
  std::string reference_frame;  // "" = world
  Eigen::Vector3d body_axis;
  Eigen::Vector3d reference_axis;
};

std::vector<Variant> wristArmVariants() {
  return {{"world vertical", "bottle", "", Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ()},
          {"oblique world direction", "bottle", "", Eigen::Vector3d(1, -2, 0.5),
           Eigen::Vector3d(0.3, -1, 2)},
          {"direction on the upper arm", "hand", "upper_arm", Eigen::Vector3d(0, 1, 1),
           Eigen::Vector3d(1, 0, 0.2)}};
}

std::vector<Variant> asimoVariants() {
  return {
      {"bottle to vertical", "bottle_tip", "", Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ()},
      {"bottle to glass axis", "bottle_tip", "glass_orifice", Eigen::Vector3d::UnitZ(),
       Eigen::Vector3d::UnitZ()},
      {"camera to oblique direction", "head_camera", "", Eigen::Vector3d::UnitZ(),
       Eigen::Vector3d(1, 0.5, -0.3)}};
}

/// Row 0 is d phi/dq away from the poles; row 1 has zero error and the maximal softness.
void checkRegularJacobians(const wbik::Model& model, const Variant& v, unsigned seed) {
  SCOPED_TRACE(v.name);
  std::mt19937 rng(seed);
  wbik::Attitude1DTask task(model, v.frame, v.body_axis,
                            wbik::FrameAxis{v.reference_frame, v.reference_axis});
  const int frame = model.frameIndex(v.frame);
  const int ref = v.reference_frame.empty() ? -1 : model.frameIndex(v.reference_frame);
  const Eigen::Vector3d body = v.body_axis.normalized(), e_local = v.reference_axis.normalized();
  int tested = 0;
  double worst = 0.0;
  while (tested < 120) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    const Eigen::Vector3d angles =
        anglesFromScratch(model, q, frame, body, ref, e_local, Eigen::Vector3d::UnitX());
    if (std::min(angles[0], kPi - angles[0]) < task.options().outer_zone + 1.0 * kDeg) continue;
    ++tested;
    task.setReference(scalar(0.7));
    const Evaluation ev = evaluate(task, model, q);
    ASSERT_EQ(task.poleWeight(), 0.0);
    EXPECT_NEAR(task.angle(), angles[0], 1e-12);
    const Eigen::MatrixXd dphi = wbik_test::manifoldFiniteDifferenceJacobian(
        model,
        [&](const Eigen::VectorXd& x) {
          return scalar(
              anglesFromScratch(model, x, frame, body, ref, e_local, Eigen::Vector3d::UnitX())[0]);
        },
        q);
    worst = std::max(worst, (ev.J.row(0) - dphi.row(0)).cwiseAbs().maxCoeff());
    EXPECT_NEAR(ev.error[0], 0.7 - angles[0], 1e-12);
    EXPECT_EQ(ev.error[1], 0.0);
    EXPECT_EQ(ev.softness[0], 0.0);
    EXPECT_EQ(ev.softness[1], task.options().max_softness);
    // The held axis follows the regular tilt axis e x a.
    const Eigen::Vector3d a = task.currentAxis(), e = task.referenceDirection();
    EXPECT_LT((task.heldAxis() - e.cross(a).normalized()).norm(), 1e-12);
    EXPECT_TRUE(ev.J.allFinite());
  }
  EXPECT_LT(worst, 1e-6) << "largest |row 0 - d phi/dq|";
}

TEST(Attitude1DTask, RowZeroIsTheAngleDerivativeAwayFromThePolesOnAWristArm) {
  const wbik::Model model = wristArm();
  unsigned seed = 11;
  for (const Variant& v : wristArmVariants())
    checkRegularJacobians(model, v, seed++);
}

TEST(Attitude1DTask, RowZeroIsTheAngleDerivativeAwayFromThePolesOnAsimo) {
  const wbik::Model& model = wbik_test::asimo();
  unsigned seed = 21;
  for (const Variant& v : asimoVariants())
    checkRegularJacobians(model, v, seed++);
}

/// Near the poles: row 0 = (1-w) d phi/dq + w d psi/dq, row 1 = d chi/dq, with psi and chi taken
/// about the held axis; errors and softness as documented. `pole` is 0 or pi; the distance to
/// it is drawn in [lo, hi].
void checkPoleJacobians(const wbik::Model& model, const Variant& v, double pole, double lo,
                        double hi, unsigned seed) {
  SCOPED_TRACE(v.name + (pole == 0.0 ? " near 0" : " near 180"));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> distance(lo, hi);
  const int frame = model.frameIndex(v.frame);
  const int ref = v.reference_frame.empty() ? -1 : model.frameIndex(v.reference_frame);
  const Eigen::Vector3d body = v.body_axis.normalized();
  double worst0 = 0.0, worst1 = 0.0;
  int tested = 0;
  while (tested < 100) {
    const Eigen::VectorXd q1 = wbik_test::randomConfiguration(model, rng);
    // Choose e so that the body axis is `distance` away from the pole at q1.
    const Eigen::Vector3d a = frameRotation(model, q1, frame) * body;
    Eigen::Vector3d e_world =
        Eigen::AngleAxisd(distance(rng), randomPerpendicular(a, rng)).toRotationMatrix() * a;
    if (pole != 0.0) e_world = -e_world;
    const Eigen::Vector3d e_local = frameRotation(model, q1, ref).transpose() * e_world;
    wbik::Attitude1DTask task(model, v.frame, v.body_axis,
                              wbik::FrameAxis{v.reference_frame, e_local});
    evaluate(task, model, q1);  // picks the held axis
    // Evaluate a little away from q1, so that the body axis has left the plane orthogonal to h.
    Eigen::VectorXd q = q1;
    std::normal_distribution<double> step(0.0, 0.004);
    for (Eigen::Index i = 0; i < q.size(); ++i)
      q[i] += step(rng);
    const double reference = std::uniform_real_distribution<double>(0.0, kPi)(rng);
    task.setReference(scalar(reference));
    const Evaluation ev = evaluate(task, model, q);
    const double m = std::min(task.angle(), kPi - task.angle());
    if (m <= lo || m >= hi) continue;  // the perturbation left the zone under test
    ++tested;
    const double w = task.poleWeight();
    EXPECT_GT(w, 0.0);
    if (hi <= task.options().inner_zone) {
      EXPECT_EQ(w, 1.0);
    }

    const Eigen::Vector3d h_local = frameRotation(model, q, ref).transpose() * task.heldAxis();
    const auto angles = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
      return anglesFromScratch(model, x, frame, body, ref, e_local.normalized(), h_local);
    };
    const Eigen::Vector3d now = angles(q);
    EXPECT_NEAR(task.inPlaneAngle(), now[1], 1e-12);
    EXPECT_NEAR(task.outOfPlaneAngle(), now[2], 1e-12);
    const Eigen::MatrixXd D = wbik_test::manifoldFiniteDifferenceJacobian(model, angles, q);
    const Eigen::RowVectorXd expected0 = (1.0 - w) * D.row(0) + w * D.row(1);
    worst0 = std::max(worst0, (ev.J.row(0) - expected0).cwiseAbs().maxCoeff());
    worst1 = std::max(worst1, (ev.J.row(1) - D.row(2)).cwiseAbs().maxCoeff());

    double psi_error = reference - now[1];
    while (psi_error > kPi)
      psi_error -= 2.0 * kPi;
    while (psi_error <= -kPi)
      psi_error += 2.0 * kPi;
    EXPECT_NEAR(ev.error[0], (1.0 - w) * (reference - now[0]) + w * psi_error, 1e-12);
    EXPECT_NEAR(ev.error[1], -now[2], 1e-12);
    EXPECT_EQ(ev.softness[0], 0.0);
    EXPECT_NEAR(ev.softness[1], std::min(1.0 / (w * w) - 1.0, 1e9), 1e-9);
  }
  EXPECT_LT(worst0, 1e-6) << "largest |row 0 - ((1-w) d phi/dq + w d psi/dq)|";
  EXPECT_LT(worst1, 1e-6) << "largest |row 1 - d chi/dq|";
}

TEST(Attitude1DTask, PoleRowsAreDerivativesOfTheHeldAxisAngles) {
  const wbik::Model model = wristArm();
  const wbik::Attitude1DOptions o;
  unsigned seed = 31;
  for (const Variant& v : wristArmVariants()) {
    for (double pole : {0.0, kPi}) {
      checkPoleJacobians(model, v, pole, 0.0, o.inner_zone, seed++);
      checkPoleJacobians(model, v, pole, o.inner_zone, o.outer_zone, seed++);
    }
  }
  for (const Variant& v : asimoVariants()) {
    checkPoleJacobians(wbik_test::asimo(), v, 0.0, 0.0, o.inner_zone, seed++);
    checkPoleJacobians(wbik_test::asimo(), v, kPi, o.inner_zone, o.outer_zone, seed++);
  }
}

TEST(Attitude1DTask, PoleWeightIsAContinuouslyDifferentiableSmoothstep) {
  const wbik::Model model = wristArm();
  wbik::Attitude1DTask task(model, "bottle");
  const wbik::Attitude1DOptions& o = task.options();
  // Tilt the bottle about the forearm roll axis (world x at q = 0): phi equals the roll angle.
  const auto weightAt = [&](double phi) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
    q[2] = phi;
    evaluate(task, model, q);
    EXPECT_NEAR(task.angle(), std::abs(phi), 1e-12);
    return task.poleWeight();
  };
  EXPECT_EQ(weightAt(0.0), 1.0);
  EXPECT_EQ(weightAt(o.inner_zone), 1.0);
  EXPECT_EQ(weightAt(o.outer_zone), 0.0);
  EXPECT_EQ(weightAt(kPi / 2), 0.0);
  EXPECT_NEAR(weightAt(0.5 * (o.inner_zone + o.outer_zone)), 0.5, 1e-12);
  EXPECT_NEAR(weightAt(kPi - 0.5 * (o.inner_zone + o.outer_zone)), 0.5, 1e-12);
  // Slopes vanish at both ends of the blend (C1), and the weight is monotonic inside it.
  const double d = 1e-7;
  EXPECT_NEAR((weightAt(o.inner_zone + d) - 1.0) / d, 0.0, 1e-3);
  EXPECT_NEAR(weightAt(o.outer_zone - d) / d, 0.0, 1e-3);
  double previous = 1.0;
  for (double phi = o.inner_zone; phi <= o.outer_zone; phi += 0.05 * kDeg) {
    const double w = weightAt(phi);
    EXPECT_LE(w, previous);
    previous = w;
  }
}

TEST(Attitude1DTask, ExactPolesGiveFiniteOutputsAndUseTheInitialTiltAxis) {
  const wbik::Model model = wristArm();
  wbik::Attitude1DOptions options;
  options.initial_tilt_axis = wbik::FrameAxis{"forearm", Eigen::Vector3d(1, 0, 0.5)};
  for (double pole : {0.0, kPi}) {
    SCOPED_TRACE(pole);
    // The bottle axis exactly along +z or -z: the reference direction is chosen accordingly.
    const Eigen::Vector3d e(0, 0, pole == 0.0 ? 1.0 : -1.0);
    wbik::Attitude1DTask task(model, "bottle", Eigen::Vector3d::UnitZ(), wbik::FrameAxis{"", e},
                              options);
    task.setReference(scalar(pole));
    const Evaluation ev = evaluate(task, model, Eigen::VectorXd::Zero(4));
    EXPECT_EQ(task.angle(), pole);
    EXPECT_TRUE(ev.J.allFinite() && ev.error.allFinite() && ev.softness.allFinite());
    EXPECT_EQ(task.poleWeight(), 1.0);
    EXPECT_EQ(ev.softness[1], 0.0) << "the out-of-plane row is hard at the pole";
    // The documented fallback: the initial tilt axis projected onto the plane orthogonal to e.
    EXPECT_LT((task.heldAxis() - Eigen::Vector3d::UnitX()).norm(), 1e-15);
    EXPECT_EQ(ev.error[0], 0.0);
    EXPECT_EQ(ev.error[1], 0.0);
    // Both rows are full-rank rotations about h (row 0) and about a x h (row 1).
    EXPECT_GT(ev.J.row(0).norm(), 0.5);
    EXPECT_GT(ev.J.row(1).norm(), 0.5);
  }
  // A tilt axis parallel to e cannot be projected: some perpendicular is used, still finite.
  options.initial_tilt_axis = wbik::FrameAxis{"", Eigen::Vector3d::UnitZ()};
  wbik::Attitude1DTask task(model, "bottle", Eigen::Vector3d::UnitZ(), wbik::FrameAxis{}, options);
  const Evaluation ev = evaluate(task, model, Eigen::VectorXd::Zero(4));
  EXPECT_NEAR(task.heldAxis().norm(), 1.0, 1e-15);
  EXPECT_NEAR(task.heldAxis().z(), 0.0, 1e-15);
  EXPECT_TRUE(ev.J.allFinite() && ev.error.allFinite());
}

TEST(Attitude1DTask, LeavesBothPolesWhenTheReferenceAsksAndTiltsAboutTheHeldAxis) {
  const wbik::Model model = wristArm();
  for (double start : {0.0, kPi}) {
    for (double target : {10.0 * kDeg, 90.0 * kDeg, 170.0 * kDeg}) {
      SCOPED_TRACE(std::to_string(start) + " -> " + std::to_string(target));
      const Eigen::Vector3d e(0, 0, start == 0.0 ? 1.0 : -1.0);
      wbik::Attitude1DTask task(model, "bottle", Eigen::Vector3d::UnitZ(), wbik::FrameAxis{"", e});
      task.setReference(scalar(target));
      Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
      Evaluation ev = evaluate(task, model, q);
      const Eigen::Vector3d h0 = task.heldAxis();
      EXPECT_NEAR(ev.error[0], target - start, 1e-12);
      const double dt = 0.002;
      double max_axis_change = 0.0;
      Eigen::Vector3d h_prev = h0;
      for (int k = 0; k < 1500; ++k) {
        ev = evaluate(task, model, q);
        q += dt * ikVelocity(ev.J, (0.2 / dt) * ev.error, ev.softness, Eigen::VectorXd::Zero(4));
        max_axis_change = std::max(max_axis_change, angleBetween(h_prev, task.heldAxis()));
        h_prev = task.heldAxis();
      }
      evaluate(task, model, q);
      EXPECT_NEAR(task.angle(), target, 1e-9);
      // It left the pole about h: the held axis did not jump and the tilt is about h0.
      EXPECT_LT(max_axis_change, 1e-6);
      EXPECT_LT(angleBetween(task.heldAxis(), h0), 1e-6);
      EXPECT_TRUE(q.allFinite());
    }
  }
}

TEST(Attitude1DTask, ConvergesFromRandomStartsToReachableAngles) {
  for (int model_id = 0; model_id < 2; ++model_id) {
    const wbik::Model model = model_id == 0 ? wristArm() : wbik_test::asimo();
    const std::string frame = model_id == 0 ? "bottle" : "bottle_tip";
    SCOPED_TRACE(frame);
    std::mt19937 rng(41 + model_id);
    int converged = 0;
    const int trials = 40;
    for (int trial = 0; trial < trials; ++trial) {
      wbik::Attitude1DTask task(model, frame);
      // The target is the angle at another random configuration, so it is reachable.
      const Eigen::VectorXd q_goal = wbik_test::randomConfiguration(model, rng);
      evaluate(task, model, q_goal);
      const double target = task.angle();
      task.resetHeldAxis();
      task.setReference(scalar(target));
      Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
      for (int k = 0; k < 300; ++k) {
        const Evaluation ev = evaluate(task, model, q);
        q += ikVelocity(ev.J, 0.5 * ev.error, ev.softness, Eigen::VectorXd::Zero(model.nv()));
      }
      evaluate(task, model, q);
      ASSERT_TRUE(q.allFinite());
      if (std::abs(task.angle() - target) < 1e-8) ++converged;
    }
    EXPECT_EQ(converged, trials);
  }
}

/// The pouring profile: hold 0, ramp to 180 deg, hold, ramp back, hold (cosine ramps of `ramp` s).
double pouringReference(double t, double ramp) {
  const double t0 = 0.5, t1 = t0 + ramp, t2 = t1 + 1.0, t3 = t2 + ramp;
  if (t < t0) return 0.0;
  if (t < t1) return 0.5 * kPi * (1.0 - std::cos(kPi * (t - t0) / ramp));
  if (t < t2) return kPi;
  if (t < t3) return 0.5 * kPi * (1.0 + std::cos(kPi * (t - t2) / ramp));
  return 0.0;
}

struct TrackingResult {
  double max_error = 0.0;           // |phi - phi_ref| after each step, rad
  double max_acceleration = 0.0;    // max |qddot|, rad/s^2
  double max_acceleration_phi = 0;  // the angle phi where it occurred, rad
  double max_tilt_axis_rate = 0.0;  // fastest turn of the tilt axis, rad/s
  double max_pole_weight_seen = 0;  // to be sure the zones were crossed
  bool finite = true;
};

/// Tracks the pouring profile in closed loop with a null-space motion towards the middle of the
/// joint ranges (so that the free rotations really drift away from the poles).
TrackingResult trackPouring(const wbik::Model& model, const std::string& frame, Eigen::VectorXd q,
                            const std::vector<int>& columns, double dt, double ramp,
                            const wbik::Attitude1DOptions& options = {}) {
  wbik::Attitude1DTask task(model, frame, Eigen::Vector3d::UnitZ(), wbik::FrameAxis{}, options);
  const Eigen::VectorXd middle = 0.5 * (model.lowerLimits() + model.upperLimits());
  const double duration = 0.5 + ramp + 1.0 + ramp + 0.5;
  const double gain = 0.8;
  TrackingResult r;
  Eigen::VectorXd qdot_prev = Eigen::VectorXd::Zero(model.nv());
  Eigen::Vector3d h_prev = Eigen::Vector3d::Zero();
  const int steps = static_cast<int>(std::round(duration / dt));
  for (int k = 0; k < steps; ++k) {
    // Position-level IK: the step aims at the reference of the time it ends at.
    task.setReference(scalar(pouringReference((k + 1) * dt, ramp)));
    const Evaluation ev = evaluate(task, model, q);
    if (k > 0)
      r.max_tilt_axis_rate =
          std::max(r.max_tilt_axis_rate, angleBetween(h_prev, task.tiltAxis()) / dt);
    h_prev = task.tiltAxis();
    r.max_pole_weight_seen = std::max(r.max_pole_weight_seen, task.poleWeight());
    const Eigen::VectorXd z = -0.5 * (q - middle);
    const Eigen::VectorXd qdot = ikVelocity(ev.J, (gain / dt) * ev.error, ev.softness, z, columns);
    // The first step starts from rest, a jump of the test's null-space motion, not of the task.
    const double acceleration = ((qdot - qdot_prev) / dt).cwiseAbs().maxCoeff();
    if (k > 1 && acceleration > r.max_acceleration) {
      r.max_acceleration = acceleration;
      r.max_acceleration_phi = task.angle();
    }
    qdot_prev = qdot;
    q += dt * qdot;
    evaluate(task, model, q);
    r.max_error =
        std::max(r.max_error, std::abs(task.angle() - pouringReference((k + 1) * dt, ramp)));
    r.finite = r.finite && q.allFinite();
  }
  return r;
}

void print(const char* what, double dt, const TrackingResult& r) {
  std::printf(
      "%s, dt %.3f s: max |phi error| %.4f deg, max |qddot| %.3f rad/s^2 (at phi %.1f "
      "deg), tilt axis turning at up to %.1f deg/s\n",
      what, dt, r.max_error / kDeg, r.max_acceleration, r.max_acceleration_phi / kDeg,
      r.max_tilt_axis_rate / kDeg);
}

/// Upright bottle (pitch and wrist cancel) away from the middle of the ranges, so that the
/// null-space motion turns the arm while it pours.
Eigen::VectorXd uprightWristArmPosture() {
  return Eigen::Vector4d(0.3, -0.4, 0.0, 0.4);
}

/// docs/attitude-tasks.md, "Measured", one row: per dt of 1, 2 and 5 ms the largest |phi - phi_ref|
/// [deg] and |qddot| [rad/s^2], and the fastest turn of the tilt axis [deg/s]. The tests hold
/// each at most 10 % above the figure printed there; a change that moves one updates both.
struct TrackingFigures {
  double max_error_deg[3];
  double max_acceleration[3];
  double max_tilt_axis_rate_deg;
};

void expectTrackingFigures(const TrackingResult& r, int dt_index, const TrackingFigures& f) {
  EXPECT_TRUE(r.finite);
  EXPECT_EQ(r.max_pole_weight_seen, 1.0);
  EXPECT_LE(r.max_error / kDeg, 1.1 * f.max_error_deg[dt_index]);
  EXPECT_LE(r.max_acceleration, 1.1 * f.max_acceleration[dt_index]);
  EXPECT_LE(r.max_tilt_axis_rate / kDeg, 1.1 * f.max_tilt_axis_rate_deg);
}

TEST(Attitude1DTask, TracksZeroToOneEightyAndBackSmoothlyOnAWristArm) {
  const wbik::Model model = wristArm();
  const TrackingFigures documented{{0.024, 0.047, 0.118}, {8.4, 7.4, 5.9}, 68.0};
  const double steps[3] = {0.001, 0.002, 0.005};
  for (int i = 0; i < 3; ++i) {
    const double dt = steps[i];
    const TrackingResult r = trackPouring(model, "bottle", uprightWristArmPosture(), {}, dt, 3.0);
    SCOPED_TRACE(dt);
    print("wrist arm", dt, r);
    expectTrackingFigures(r, i, documented);
  }
}

TEST(Attitude1DTask, TracksZeroToOneEightyAndBackSmoothlyOnTheAsimoLeftArm) {
  const wbik::Model& model = wbik_test::asimo();
  // Forearm pointing forward: the bottle stands upright (its axis is the hand's x axis).
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  q[model.dofIndex("l_elbow")] = -kPi / 2;
  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  const Eigen::Vector3d axis =
      data.frame_pose[static_cast<std::size_t>(model.frameIndex("bottle_tip"))].linear().col(2);
  ASSERT_LT(angleBetween(axis, Eigen::Vector3d::UnitZ()), 1e-15) << "must start exactly at 0";
  std::vector<int> arm;
  for (const char* dof :
       {"l_shoulder_pitch", "l_shoulder_roll", "l_shoulder_yaw", "l_elbow", "l_wrist"})
    arm.push_back(model.dofIndex(dof));
  const TrackingFigures documented{{0.024, 0.047, 0.118}, {4.5, 3.8, 3.0}, 220.0};
  const double steps[3] = {0.001, 0.002, 0.005};
  for (int i = 0; i < 3; ++i) {
    const double dt = steps[i];
    const TrackingResult r = trackPouring(model, "bottle_tip", q, arm, dt, 3.0);
    SCOPED_TRACE(dt);
    print("ASIMO left arm", dt, r);
    expectTrackingFigures(r, i, documented);
  }
}

TEST(Attitude1DTask, WithoutPoleZonesTheSameTrackingJumps) {
  // The metrics above can fail: with vanishing zones the tilt axis is e x a near the poles.
  const wbik::Model& model = wbik_test::asimo();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  q[model.dofIndex("l_elbow")] = -kPi / 2;
  std::vector<int> arm;
  for (const char* dof :
       {"l_shoulder_pitch", "l_shoulder_roll", "l_shoulder_yaw", "l_elbow", "l_wrist"})
    arm.push_back(model.dofIndex(dof));
  wbik::Attitude1DOptions tiny;
  tiny.inner_zone = 1e-5;
  tiny.outer_zone = 2e-5;
  const TrackingResult r = trackPouring(model, "bottle_tip", q, arm, 0.002, 3.0, tiny);
  print("ASIMO left arm without pole zones", 0.002, r);
  EXPECT_GT(r.max_tilt_axis_rate, 20.0 * kPi);
  EXPECT_GT(r.max_acceleration, 100.0);
  // docs/attitude-tasks.md, "Measured", third row: at most 10 % above the figures printed there.
  EXPECT_LE(r.max_error / kDeg, 1.1 * 0.13);
  EXPECT_LE(r.max_acceleration, 1.1 * 550.0);
  EXPECT_LE(r.max_tilt_axis_rate / kDeg, 1.1 * 44000.0);
}

TEST(Attitude1DTask, ResetHeldAxisTakesTheAxisFromTheCurrentMotion) {
  const wbik::Model model = wristArm();
  wbik::Attitude1DTask task(model, "bottle");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
  q[2] = 4.0 * kDeg;  // inside the blend band: the first update takes the regular axis
  evaluate(task, model, q);
  EXPECT_LT((task.heldAxis() - Eigen::Vector3d::UnitX()).norm(), 1e-12)
      << "the bottle axis is e turned by +4 deg about +x";
  q[2] = -4.0 * kDeg;  // the other side: the held axis contradicts the motion and is re-seeded
  evaluate(task, model, q);
  EXPECT_LT((task.heldAxis() + Eigen::Vector3d::UnitX()).norm(), 1e-12);
  q[2] = 0.5 * kDeg;  // inner zone: held, although the bottle is now on the +x side again
  evaluate(task, model, q);
  EXPECT_LT((task.heldAxis() + Eigen::Vector3d::UnitX()).norm(), 1e-12);
  task.resetHeldAxis();
  q[2] = 0.0;
  q[3] = 1.0 * kDeg;  // inner zone after a reset: the initial tilt axis (bottle x, projected)
  evaluate(task, model, q);
  EXPECT_LT((task.heldAxis() - Eigen::Vector3d::UnitX()).norm(), 1e-12);
}

TEST(Attitude1DTask, ReferenceValidationAndSetUpErrors) {
  const wbik::Model model = wristArm();
  wbik::Attitude1DTask task(model, "bottle");
  EXPECT_EQ(task.dim(), 2);
  EXPECT_EQ(task.commandSize(), 1);
  EXPECT_EQ(task.name(), "attitude_1d(bottle)");
  EXPECT_TRUE(task.referenceIsValid());
  for (double good : {0.0, 1.0, kPi}) {
    task.setReference(scalar(good));
    EXPECT_TRUE(task.referenceIsValid()) << good;
  }
  for (double bad : {-1e-9, kPi + 1e-9, std::nan(""), double(INFINITY)}) {
    task.setReference(scalar(bad));
    EXPECT_FALSE(task.referenceIsValid()) << bad;
  }
  EXPECT_THROW(task.setReference(Eigen::VectorXd::Zero(2)), std::invalid_argument);
  EXPECT_THROW(task.setReference(Eigen::VectorXd::Zero(0)), std::invalid_argument);

  using wbik::FrameAxis;
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  EXPECT_THROW(wbik::Attitude1DTask(model, "botle"), wbik::ModelError);
  EXPECT_THROW(wbik::Attitude1DTask(model, "bottle", z, FrameAxis{"forarm", z}), wbik::ModelError);
  wbik::Attitude1DOptions o;
  o.initial_tilt_axis = FrameAxis{"hnd", z};
  EXPECT_THROW(wbik::Attitude1DTask(model, "bottle", z, FrameAxis{}, o), wbik::ModelError);
  try {
    wbik::Attitude1DTask(model, "botle");
  } catch (const wbik::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("bottle"), std::string::npos) << e.what();
  }
  EXPECT_THROW(wbik::Attitude1DTask(model, "bottle", Eigen::Vector3d::Zero()),
               std::invalid_argument);
  EXPECT_THROW(wbik::Attitude1DTask(model, "bottle", Eigen::Vector3d(NAN, 0, 1)),
               std::invalid_argument);
  EXPECT_THROW(wbik::Attitude1DTask(model, "bottle", z, FrameAxis{"", Eigen::Vector3d::Zero()}),
               std::invalid_argument);
  EXPECT_THROW(wbik::Attitude1DTask(model, "bottle", z, FrameAxis{"bottle", z}),
               std::invalid_argument);
  o.initial_tilt_axis = FrameAxis{"hand", Eigen::Vector3d::Zero()};
  EXPECT_THROW(wbik::Attitude1DTask(model, "bottle", z, FrameAxis{}, o), std::invalid_argument);
  const auto badZones = [&](double inner, double outer, double soft) {
    wbik::Attitude1DOptions b;
    b.inner_zone = inner;
    b.outer_zone = outer;
    b.max_softness = soft;
    EXPECT_THROW(wbik::Attitude1DTask(model, "bottle", z, FrameAxis{}, b), std::invalid_argument)
        << inner << " " << outer << " " << soft;
  };
  badZones(0.0, 0.1, 1e9);
  badZones(0.1, 0.1, 1e9);
  badZones(0.1, 0.05, 1e9);
  badZones(0.1, kPi / 2, 1e9);
  badZones(NAN, 0.1, 1e9);
  badZones(0.01, 0.1, 0.0);
  badZones(0.01, 0.1, INFINITY);
}

TEST(Attitude1DTask, CommandOutsideTheRangeOfPhiIsClamped) {
  const wbik::Model model = wristArm();
  wbik::Attitude1DTask task(model, "bottle");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
  q[2] = 1.0;
  Evaluation ev = evaluate(task, model, q);
  task.setCommand(scalar(kPi + 0.3));  // e.g. an interval pushing past 180 deg
  task.error(ev.error);
  EXPECT_NEAR(ev.error[0], kPi - 1.0, 1e-12);
  task.setCommand(scalar(-0.3));
  task.error(ev.error);
  EXPECT_NEAR(ev.error[0], -1.0, 1e-12);
}

TEST(Attitude1DTask, StacksInATaskSetWithItsSoftness) {
  const wbik::Model model = wristArm();
  wbik::TaskSet tasks;
  auto& a = tasks.add<wbik::Attitude1DTask>(model, "bottle");
  auto& b = tasks.add<wbik::Attitude1DTask>(model, "hand", Eigen::Vector3d::UnitX());
  EXPECT_EQ(tasks.maxDim(), 4);
  a.setReference(scalar(0.3));
  b.setReference(scalar(1.2));
  wbik::Data data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
  q[1] = 0.6;
  wbik::forwardKinematics(model, data, q);
  Eigen::MatrixXd J(4, 4);
  tasks.resetCommands();
  ASSERT_EQ(tasks.update(model, data, J), 4);
  Eigen::VectorXd e(4), s(4);
  tasks.error(e);
  tasks.rowSoftness(s);
  EXPECT_NEAR(e[0], 0.3 - 0.6, 1e-12);
  EXPECT_NEAR(e[2], 1.2 - (kPi / 2 + 0.6), 1e-12);  // hand x pitched 0.6 rad below horizontal
  EXPECT_EQ(s[1], 1e9);
  EXPECT_EQ(s[3], 1e9);
  a.setActive(false);
  ASSERT_EQ(tasks.update(model, data, J), 2);
}

TEST(AttitudeTasks, UpdateErrorAndSoftnessDoNotAllocate) {
  const wbik::Model& model = wbik_test::asimo();
  wbik::Attitude1DOptions options1;
  options1.initial_tilt_axis = wbik::FrameAxis{"l_forearm", -Eigen::Vector3d::UnitZ()};
  wbik::Attitude1DTask world(model, "bottle_tip", Eigen::Vector3d::UnitZ(), wbik::FrameAxis{},
                             options1);
  wbik::Attitude1DTask relative(model, "bottle_tip", Eigen::Vector3d::UnitZ(),
                                wbik::FrameAxis{"glass_orifice", Eigen::Vector3d::UnitZ()});
  wbik::Attitude2DOptions options2;
  options2.fallback_axis = wbik::FrameAxis{"r_forearm", Eigen::Vector3d::UnitZ()};
  wbik::Attitude2DTask glass(model, "glass_orifice", Eigen::Vector3d::UnitZ(), options2);
  wbik::Data data(model);
  Eigen::MatrixXd J(2, model.nv());
  Eigen::VectorXd e(2), s(2);
  std::mt19937 rng(51);
  std::vector<Eigen::VectorXd> configurations;
  Eigen::VectorXd upright = Eigen::VectorXd::Zero(model.nq());
  upright[model.dofIndex("l_elbow")] = -kPi / 2;
  upright[model.dofIndex("r_elbow")] = -kPi / 2;
  configurations.push_back(upright);  // the poles and the aligned glass
  for (int i = 0; i < 20; ++i)
    configurations.push_back(wbik_test::randomConfiguration(model, rng));
  long allocations = 0;
  ASSERT_EQ(wbik_test::missedControlAllocations(), 0)
      << "the counter must count, or a zero proves nothing";
  for (const Eigen::VectorXd& q : configurations) {
    wbik::forwardKinematics(model, data, q);
    // Aligned with, opposite to and oblique to the glass axis of the upright posture.
    for (const Eigen::Vector3d& target :
         {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(-1, 0, 0.3)}) {
      glass.setReferenceAxis(target);
      wbik_test::AllocationScope scope;
      for (wbik::Attitude1DTask* t : {&world, &relative}) {
        t->resetCommand();
        t->update(model, data, J);
        t->error(e);
        t->rowSoftness(s);
      }
      glass.resetCommand();
      glass.update(model, data, J);
      glass.error(e);
      glass.rowSoftness(s);
      allocations += scope.count();
    }
  }
  EXPECT_EQ(allocations, 0);
}

TEST(Attitude1DTask, DocumentationSnippetCompilesAndDoesWhatItSays) {
  const std::string models_dir = WBIK_MODELS_DIR;
  // snippet begin: attitude-1d
  const wbik::Model model = wbik::loadUrdfFile(models_dir + "/asimo21.urdf");
  wbik::TaskSet tasks;
  // The bottle's symmetry axis (z of bottle_tip) against the world vertical, the default e.
  // Starting upright, the bottle tilts about the forearm's long axis, towards the right hand.
  wbik::Attitude1DOptions options;
  options.initial_tilt_axis = wbik::FrameAxis{"l_forearm", -Eigen::Vector3d::UnitZ()};
  auto& inclination = tasks.add<wbik::Attitude1DTask>(model, "bottle_tip", Eigen::Vector3d::UnitZ(),
                                                      wbik::FrameAxis{}, options);
  inclination.setReference(0.5 * 3.14159265358979);  // phi_ref, no allocation

  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  q[model.dofIndex("l_elbow")] = -0.5 * 3.14159265358979;  // forearm forward: bottle upright
  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  Eigen::MatrixXd J(tasks.maxDim(), model.nv());
  tasks.resetCommands();
  const int rows = tasks.update(model, data, J);  // 2 rows: phi, and the pole row
  Eigen::VectorXd error(rows), softness(rows);
  tasks.error(error);           // (phi_ref - phi, 0) here, at the pole: (pi/2, 0)
  tasks.rowSoftness(softness);  // (0, 0) at the pole, (0, 1e9) away from it
  // snippet end
  EXPECT_EQ(rows, 2);
  EXPECT_NEAR(error[0], 0.5 * kPi, 1e-12);
  EXPECT_NEAR(error[1], 0.0, 1e-12);
  EXPECT_EQ(softness[0], 0.0);
  EXPECT_EQ(softness[1], 0.0);
  // Tilting about -z of the forearm (world +x here) turns the bottle towards -y: the right hand.
  EXPECT_LT((inclination.heldAxis() - Eigen::Vector3d::UnitX()).norm(), 1e-12);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The lines between "// snippet begin: <name>" and "// snippet end" of `source`, with their
/// common indentation removed: the form the documentation shows.
std::string snippet(const std::string& source, const std::string& name) {
  const std::string begin = "// snippet begin: " + name + "\n";
  const std::size_t start = source.find(begin);
  if (start == std::string::npos) return "";
  const std::size_t first = start + begin.size();
  const std::size_t end = source.rfind('\n', source.find("// snippet end", first)) + 1;
  std::istringstream lines(source.substr(first, end - first));
  std::vector<std::string> kept;
  std::size_t indent = std::string::npos;
  for (std::string line; std::getline(lines, line);) {
    if (line.find_first_not_of(' ') != std::string::npos)
      indent = std::min(indent, line.find_first_not_of(' '));
    kept.push_back(line);
  }
  std::string out;
  for (const std::string& line : kept)
    out += (line.size() > indent ? line.substr(indent) : "") + "\n";
  return out;
}

TEST(AttitudeTasks, DocumentationShowsTheCompiledSnippetsVerbatim) {
  const std::string root = WBIK_SOURCE_DIR;
  const std::string doc = readFile(root + "/docs/attitude-tasks.md");
  ASSERT_FALSE(doc.empty());
  for (const auto& [file, name] :
       {std::pair<std::string, std::string>{"tests/test_attitude_1d_task.cpp", "attitude-1d"},
        {"tests/test_attitude_2d_task.cpp", "attitude-2d"}}) {
    const std::string code = snippet(readFile(root + "/" + file), name);
    ASSERT_GT(code.size(), 100u) << name;
    EXPECT_NE(doc.find("```cpp\n" + code + "```"), std::string::npos)
        << "docs/attitude-tasks.md must show the snippet '" << name << "' of " << file
        << " exactly:\n"
        << code;
  }
}

}  // namespace
