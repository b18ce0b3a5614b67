#include "wbik/configuration_space.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "wbik/model.hpp"

namespace wbik {

Eigen::Quaterniond so3Exp(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const double theta = std::sqrt(theta2);
  // sin(theta / 2) / theta and cos(theta / 2), with their Taylor series below 1e-4 (error
  // theta^4 / 3840 < 1e-19).
  const double s = theta < 1e-4 ? 0.5 - theta2 / 48.0 : std::sin(0.5 * theta) / theta;
  const double c = theta < 1e-4 ? 1.0 - theta2 / 8.0 : std::cos(0.5 * theta);
  return Eigen::Quaterniond(c, s * w.x(), s * w.y(), s * w.z());
}

Eigen::Vector3d so3Log(const Eigen::Quaterniond& q) {
  const double sign = q.w() < 0.0 ? -1.0 : 1.0;  // the shorter of the two ways
  const Eigen::Vector3d u = sign * q.vec();
  const double n = u.norm(), w = sign * q.w();
  // theta = 2 atan2(n, w); theta / n tends to 2 / w as n -> 0.
  const double scale =
      n < 1e-8 ? 2.0 / w * (1.0 - n * n / (3.0 * w * w)) : 2.0 * std::atan2(n, w) / n;
  return scale * u;
}

Eigen::Matrix3d so3LeftJacobian(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const double theta = std::sqrt(theta2);
  // (1 - cos t) / t^2 and (t - sin t) / t^3, with their series below 1e-2 (truncation error
  // < 1e-16; above, the cancellation in the closed forms costs < 1e-12).
  const bool small = theta < 1e-2;
  const double a =
      small ? 0.5 - theta2 / 24.0 + theta2 * theta2 / 720.0 : (1.0 - std::cos(theta)) / theta2;
  const double b = small ? 1.0 / 6.0 - theta2 / 120.0 + theta2 * theta2 / 5040.0
                         : (theta - std::sin(theta)) / (theta2 * theta);
  Eigen::Matrix3d W;
  W << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return Eigen::Matrix3d::Identity() + a * W + b * W * W;
}

Eigen::Matrix3d so3LeftJacobianInverse(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const double theta = std::sqrt(theta2);
  // (1 - t sin t / (2 (1 - cos t))) / t^2 = 1/12 + t^2/720 + t^4/30240 + ...; at t = pi it is
  // 1 / pi^2. The series below 1e-2, as for V.
  const double c = theta < 1e-2
                       ? 1.0 / 12.0 + theta2 / 720.0 + theta2 * theta2 / 30240.0
                       : (1.0 - theta * std::sin(theta) / (2.0 * (1.0 - std::cos(theta)))) / theta2;
  Eigen::Matrix3d W;
  W << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return Eigen::Matrix3d::Identity() - 0.5 * W + c * W * W;
}

void se3Exp(const Eigen::Matrix<double, 6, 1>& xi, Eigen::Vector3d& translation,
            Eigen::Quaterniond& rotation) {
  const Eigen::Vector3d w = xi.tail<3>();
  rotation = so3Exp(w);
  translation.noalias() = so3LeftJacobian(w) * xi.head<3>();
}

Eigen::Matrix<double, 6, 1> se3Log(const Eigen::Vector3d& translation,
                                   const Eigen::Quaterniond& rotation) {
  Eigen::Matrix<double, 6, 1> xi;
  const Eigen::Vector3d w = so3Log(rotation);
  xi.tail<3>() = w;
  xi.head<3>().noalias() = so3LeftJacobianInverse(w) * translation;
  return xi;
}

namespace detail {

Eigen::Quaterniond baseQuaternion(const double* q) {
  return Eigen::Quaterniond(q[6], q[3], q[4], q[5]);
}

void storeBaseQuaternion(const Eigen::Quaterniond& r, double* q) {
  q[3] = r.x();
  q[4] = r.y();
  q[5] = r.z();
  q[6] = r.w();
}

void integrateFloatingJoints(const Model& model, const double* q, const double* v, double dt,
                             double* q_out) {
  for (int f : model.floatingJoints()) {
    const std::size_t u = static_cast<std::size_t>(f);
    const int qi = model.jointPositionIndices()[u];
    const int vi = model.jointDofs()[u];
    const Eigen::Matrix<double, 6, 1> xi =
        dt * Eigen::Map<const Eigen::Matrix<double, 6, 1>>(v + vi);
    Eigen::Vector3d dp;
    Eigen::Quaterniond dr;
    se3Exp(xi, dp, dr);
    const Eigen::Quaterniond r = baseQuaternion(q + qi).normalized();
    const Eigen::Vector3d p = Eigen::Map<const Eigen::Vector3d>(q + qi) + r * dp;
    Eigen::Map<Eigen::Vector3d>(q_out + qi) = p;
    storeBaseQuaternion((r * dr).normalized(), q_out + qi);
  }
}

}  // namespace detail

bool integrate(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& v, double dt,
               Eigen::Ref<Eigen::VectorXd> q_out) {
  if (q.size() != model.nq() || q_out.size() != model.nq() || v.size() != model.nv()) return false;
  if (model.floatingJoints().empty()) {
    q_out = q + dt * v;
    return true;
  }
  const auto& position_of = model.positionIndexOfVelocity();
  for (int i = 0; i < model.nv(); ++i) {
    const int p = position_of[static_cast<std::size_t>(i)];
    if (p >= 0) q_out[p] = q[p] + dt * v[i];
  }
  detail::integrateFloatingJoints(model, q.data(), v.data(), dt, q_out.data());
  return true;
}

bool difference(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q0,
                const Eigen::Ref<const Eigen::VectorXd>& q1, Eigen::Ref<Eigen::VectorXd> v) {
  if (q0.size() != model.nq() || q1.size() != model.nq() || v.size() != model.nv()) return false;
  const auto& position_of = model.positionIndexOfVelocity();
  for (int i = 0; i < model.nv(); ++i) {
    const int p = position_of[static_cast<std::size_t>(i)];
    if (p >= 0) v[i] = q1[p] - q0[p];
  }
  for (int f : model.floatingJoints()) {
    const std::size_t u = static_cast<std::size_t>(f);
    const int qi = model.jointPositionIndices()[u];
    const int vi = model.jointDofs()[u];
    const Eigen::Quaterniond r0 = detail::baseQuaternion(q0.data() + qi).normalized();
    const Eigen::Quaterniond r1 = detail::baseQuaternion(q1.data() + qi).normalized();
    const Eigen::Vector3d dp = r0.conjugate() * (q1.segment<3>(qi) - q0.segment<3>(qi));
    v.segment<6>(vi) = se3Log(dp, r0.conjugate() * r1);
  }
  return true;
}

bool normalize(const Model& model, Eigen::Ref<Eigen::VectorXd> q) {
  if (q.size() != model.nq()) return false;
  for (int f : model.floatingJoints()) {
    const int qi = model.jointPositionIndices()[static_cast<std::size_t>(f)];
    const double n = q.segment<4>(qi + 3).norm();
    if (!(n > 0.0) || !std::isfinite(n)) return false;
  }
  for (int f : model.floatingJoints()) {
    const int qi = model.jointPositionIndices()[static_cast<std::size_t>(f)];
    q.segment<4>(qi + 3).normalize();
  }
  return true;
}

Eigen::VectorXd neutralConfiguration(const Model& model) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  for (int f : model.floatingJoints())
    q[model.jointPositionIndices()[static_cast<std::size_t>(f)] + 6] = 1.0;
  return q;
}

}  // namespace wbik
