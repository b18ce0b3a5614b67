#pragma once
// Shared helpers of the tests: models, random configurations, finite differences, poisoned Data.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include "wbik/configuration_space.hpp"
#include "wbik/data.hpp"
#include "wbik/model.hpp"
#include "wbik/random_configuration.hpp"
#include "wbik/urdf.hpp"

namespace wbik_test {

inline std::string modelPath(const std::string& file) {
  return std::string(WBIK_MODELS_DIR) + "/" + file;
}
inline std::string sharedUrdfDir() {
  return WBIK_SHARED_URDF_DIR;
}
inline bool haveSharedUrdfs() {
  return std::filesystem::is_directory(sharedUrdfDir());
}

inline const wbik::Model& asimo() {
  static const wbik::Model model = wbik::loadUrdfFile(modelPath("asimo21.urdf"));
  return model;
}

using wbik::randomConfiguration;

/// Central finite-difference Jacobian of f: R^n -> R^m at x.
inline Eigen::MatrixXd finiteDifferenceJacobian(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x,
    double h = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    J.col(i) = (f(xp) - f(xm)) / (2.0 * h);
  }
  return J;
}

/// Central finite-difference Jacobian on the configuration space: column i is
/// (f(q (+) h e_i) - f(q (+) -h e_i)) / 2h with (+) wbik::integrate, for the nv velocity
/// coordinates (for a model without floating joints the same as finiteDifferenceJacobian).
inline Eigen::MatrixXd manifoldFiniteDifferenceJacobian(
    const wbik::Model& model, const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
    const Eigen::VectorXd& q, double h = 1e-6) {
  const Eigen::VectorXd f0 = f(q);
  Eigen::MatrixXd J(f0.size(), model.nv());
  Eigen::VectorXd qp(model.nq()), qm(model.nq());
  for (int i = 0; i < model.nv(); ++i) {
    const Eigen::VectorXd e = Eigen::VectorXd::Unit(model.nv(), i);
    wbik::integrate(model, q, e, h, qp);
    wbik::integrate(model, q, e, -h, qm);
    J.col(i) = (f(qp) - f(qm)) / (2.0 * h);
  }
  return J;
}

/// Every joint position, sine, cosine, pose (rotation and translation blocks) and axis set to
/// NaN, so that what a computation leaves untouched shows.
inline void fillWithNaN(wbik::Data& data) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  data.joint_position.setConstant(nan);
  data.joint_sin.setConstant(nan);
  data.joint_cos.setConstant(nan);
  for (Eigen::Isometry3d& T : data.joint_pose) {
    T.linear().setConstant(nan);
    T.translation().setConstant(nan);
  }
  for (Eigen::Vector3d& a : data.joint_axis)
    a.setConstant(nan);
  for (Eigen::Isometry3d& T : data.frame_pose) {
    T.linear().setConstant(nan);
    T.translation().setConstant(nan);
  }
}

}  // namespace wbik_test
