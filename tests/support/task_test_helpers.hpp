#pragma once
// Shared by the task tests: a small branched model with every joint kind, the finite-difference
// check of a task's Jacobian and a plain pseudo-inverse loop that drives one task to its target.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <functional>
#include <random>

#include "support/test_support.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model_builder.hpp"
#include "wbik/task.hpp"

namespace wbik_test {

inline Eigen::Isometry3d pose(const Eigen::Vector3d& t, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = t;
  T.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

/// A floating pelvis with a torso and two arms: revolute, continuous, prismatic, fixed and mimic
/// joints, skewed axes and rotated placements, so that no Jacobian term hides behind a zero.
/// Frames: links ground, pelvis, torso, l_upper, l_lower, l_hand, r_upper, r_lower, r_hand,
/// r_tool; operational frames l_tip, r_tip, head.
inline const wbik::Model& smallTree() {
  static const wbik::Model model = [] {
    using wbik::JointType;
    wbik::ModelBuilder b;
    auto link = [&](const char* name, double mass, const Eigen::Vector3d& com) {
      wbik::LinkSpec l;
      l.name = name;
      l.mass = mass;
      l.center_of_mass = com;
      l.inertia = 0.01 * mass * Eigen::Matrix3d::Identity();
      b.addLink(l);
    };
    auto joint = [&](const char* name, JointType type, const char* parent, const char* child,
                     const Eigen::Isometry3d& origin, const Eigen::Vector3d& axis) {
      wbik::JointSpec j;
      j.name = name;
      j.type = type;
      j.parent = parent;
      j.child = child;
      j.origin = origin;
      j.axis = axis;
      if (type == JointType::Revolute || type == JointType::Prismatic) {
        j.lower = type == JointType::Prismatic ? -0.2 : -2.5;
        j.upper = type == JointType::Prismatic ? 0.3 : 2.5;
        j.velocity = 2.0;
      }
      b.addJoint(j);
    };
    link("ground", 0.0, Eigen::Vector3d::Zero());
    link("pelvis", 6.0, Eigen::Vector3d(0.01, -0.02, 0.05));
    link("torso", 9.0, Eigen::Vector3d(0.02, 0.0, 0.2));
    link("l_upper", 2.0, Eigen::Vector3d(0.0, 0.12, -0.01));
    link("l_lower", 1.5, Eigen::Vector3d(0.1, 0.0, 0.02));
    link("l_hand", 0.4, Eigen::Vector3d(0.03, 0.01, 0.0));
    link("r_upper", 2.0, Eigen::Vector3d(0.0, -0.12, 0.01));
    link("r_lower", 1.5, Eigen::Vector3d(0.1, 0.02, 0.0));
    link("r_hand", 0.4, Eigen::Vector3d(0.02, 0.0, -0.01));
    link("r_tool", 0.3, Eigen::Vector3d(0.05, 0.0, 0.0));
    joint("base", JointType::Floating, "ground", "pelvis", pose({0, 0, 0.8}, {0, 0, 0}),
          Eigen::Vector3d::UnitX());
    joint("waist", JointType::Continuous, "pelvis", "torso", pose({0.0, 0.0, 0.15}, {0.1, 0, 0}),
          Eigen::Vector3d(0.1, 0.2, 1.0));
    joint("l_shoulder", JointType::Revolute, "torso", "l_upper",
          pose({0.02, 0.2, 0.35}, {0.3, -0.2, 0.1}), Eigen::Vector3d(0.0, 1.0, 0.3));
    joint("l_elbow", JointType::Revolute, "l_upper", "l_lower", pose({0.0, 0.25, 0.0}, {0, 0.4, 0}),
          Eigen::Vector3d(1.0, 0.0, 0.2));
    joint("l_slide", JointType::Prismatic, "l_lower", "l_hand", pose({0.22, 0.0, 0.0}, {0, 0, 0.3}),
          Eigen::Vector3d(1.0, 0.1, 0.0));
    joint("r_shoulder", JointType::Revolute, "torso", "r_upper",
          pose({0.02, -0.2, 0.35}, {-0.3, 0.1, -0.2}), Eigen::Vector3d(0.2, 1.0, 0.0));
    joint("r_elbow", JointType::Revolute, "r_upper", "r_lower",
          pose({0.0, -0.25, 0.0}, {0, 0, 0.5}), Eigen::Vector3d(0.0, 0.3, 1.0));
    wbik::JointSpec wrist;
    wrist.name = "r_wrist";
    wrist.type = JointType::Revolute;
    wrist.parent = "r_lower";
    wrist.child = "r_hand";
    wrist.origin = pose({0.24, 0.0, 0.01}, {0.2, 0, 0});
    wrist.axis = Eigen::Vector3d(1.0, 0.0, 0.0);
    wrist.lower = -3.0;
    wrist.upper = 3.0;
    wrist.velocity = 2.0;
    wrist.mimic = wbik::MimicSpec{"r_elbow", -0.7, 0.2};
    b.addJoint(wrist);
    joint("r_grip", JointType::Fixed, "r_hand", "r_tool", pose({0.06, 0.0, 0.0}, {0, 0.3, 0}),
          Eigen::Vector3d::UnitX());
    b.addFrame("l_tip", "l_hand", pose({0.08, 0.01, -0.02}, {0.5, 0.2, 0}));
    b.addFrame("r_tip", "r_tool", pose({0.1, 0.0, 0.02}, {0, -0.4, 0.3}));
    b.addFrame("head", "torso", pose({0.05, 0.0, 0.5}, {0, 0.2, 0}));
    return b.build();
  }();
  return model;
}

/// The committed model: a test that needs it fails (never skips) when it is missing.
inline bool haveAsimo() {
  return std::filesystem::exists(modelPath("asimo21.urdf"));
}

/// Runs forward kinematics at q and the task's update; returns the Jacobian.
inline Eigen::MatrixXd evaluate(const wbik::Model& model, wbik::Data& data, wbik::Task& task,
                                const Eigen::VectorXd& q) {
  Eigen::MatrixXd J(task.dim(), model.nv());
  wbik::forwardKinematics(model, data, q);
  task.update(model, data, J);
  return J;
}

/// max |J - J_fd| of the task's Jacobian against central differences of `value` (a function of
/// the task after its update, e.g. its value() as a vector).
inline double jacobianError(const wbik::Model& model, wbik::Task& task, const Eigen::VectorXd& q,
                            const std::function<Eigen::VectorXd()>& value) {
  wbik::Data data(model);
  const Eigen::MatrixXd fd = manifoldFiniteDifferenceJacobian(
      model,
      [&](const Eigen::VectorXd& x) {
        evaluate(model, data, task, x);
        return value();
      },
      q);
  const Eigen::MatrixXd J = evaluate(model, data, task, q);
  return (J - fd).cwiseAbs().maxCoeff();
}

/// The largest Jacobian error over `samples` random configurations (fixed seed).
inline double maxJacobianError(const wbik::Model& model, wbik::Task& task,
                               const std::function<Eigen::VectorXd()>& value, int samples = 100,
                               unsigned seed = 7) {
  std::mt19937 rng(seed);
  double worst = 0.0;
  for (int s = 0; s < samples; ++s)
    worst = std::max(worst, jacobianError(model, task, randomConfiguration(model, rng), value));
  return worst;
}

/// The plain loop q <- q (+) J^T (J J^T + 1e-9 I)^-1 e (full Newton steps: limiting the step was
/// tried and stalls more often near singular arm poses); returns the final error norm and
/// leaves the final q in `q`.
inline double driveToTarget(const wbik::Model& model, wbik::Task& task, Eigen::VectorXd& q,
                            int iterations = 300) {
  wbik::Data data(model);
  Eigen::MatrixXd J(task.dim(), model.nv());
  Eigen::VectorXd e(task.dim());
  const Eigen::MatrixXd damping = 1e-9 * Eigen::MatrixXd::Identity(task.dim(), task.dim());
  for (int it = 0; it < iterations; ++it) {
    wbik::forwardKinematics(model, data, q);
    task.update(model, data, J);
    task.error(e);
    const Eigen::VectorXd dq = J.transpose() * (J * J.transpose() + damping).ldlt().solve(e);
    wbik::integrate(model, q, dq, 1.0, q);
  }
  wbik::forwardKinematics(model, data, q);
  task.update(model, data, J);
  task.error(e);
  return e.norm();
}

}  // namespace wbik_test
