#include "wbik/solver/joint_velocity_bounds.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "wbik/model.hpp"
#include "wbik/solver/saturation_report.hpp"

namespace wbik {

JointVelocityBounds::JointVelocityBounds(const Model& model, bool position_limits,
                                         bool velocity_limits, double position_margin,
                                         const Eigen::VectorXd& acceleration_limits)
    : model_(model) {
  const int nv = model.nv();
  held_.assign(static_cast<std::size_t>(nv), false);
  lower_position_.resize(nv);
  upper_position_.resize(nv);
  velocity_limit_.resize(nv);
  acceleration_limit_.resize(nv);
  lower_.resize(nv);
  upper_.resize(nv);
  configure(position_limits, velocity_limits, position_margin, acceleration_limits);
}

void JointVelocityBounds::configure(bool position_limits, bool velocity_limits,
                                    double position_margin,
                                    const Eigen::VectorXd& acceleration_limits) {
  const int nv = model_.nv();
  if (!std::isfinite(position_margin) || position_margin < 0.0)
    throw std::invalid_argument("joint limits: position_margin must be finite and >= 0");
  if (acceleration_limits.size() != 0 &&
      (acceleration_limits.size() != nv || acceleration_limits.hasNaN() ||
       (acceleration_limits.array() <= 0.0).any()))
    throw std::invalid_argument(
        "joint limits: acceleration_limits must be empty or nv values > 0 (inf = none)");
  position_limits_ = position_limits;
  velocity_limits_ = velocity_limits;
  margin_ = position_margin;
  accelerations_ = acceleration_limits;
  has_acceleration_ = accelerations_.size() != 0 && accelerations_.array().isFinite().any();
  update();
}

void JointVelocityBounds::setHeldOut(const std::vector<bool>& held) {
  if (held.size() != held_.size()) throw std::invalid_argument("joint limits: nv flags");
  held_ = held;
  update();
}

void JointVelocityBounds::compute(const double* q, const double* previous_qdot, double dt) {
  computeAndCheck(q, previous_qdot, dt, nullptr);
}

bool JointVelocityBounds::computeAndCheck(const double* q, const double* previous_qdot, double dt,
                                          const double* qdot) {
  const int nv = model_.nv();
  const double inverse_dt = 1.0 / dt;
  bool empty = false, inside = true;
  if (!has_acceleration_) {
    for (int i = 0; i < nv; ++i) {
      // Unbounded coordinates have infinite position limits, and (inf - q) / dt stays inf.
      const double v = velocity_limit_[i];
      const double lo = std::max(-v, (lower_position_[i] - q[i]) * inverse_dt);
      const double hi = std::min(v, (upper_position_[i] - q[i]) * inverse_dt);
      lower_[i] = lo;
      upper_[i] = hi;
      empty |= !(lo <= hi);
      if (qdot) inside &= (qdot[i] >= lo) & (qdot[i] <= hi);
    }
    if (empty)
      for (int i = 0; i < nv; ++i)
        if (!(lower_[i] <= upper_[i])) {
          shrinkToNearest(i, -velocity_limit_[i], velocity_limit_[i], q[i], dt);
          if (qdot) inside &= qdot[i] == lower_[i];
        }
    return inside;
  }
  for (int i = 0; i < nv; ++i) {
    const double v = velocity_limit_[i], a = acceleration_limit_[i];
    double lo = -v, hi = v;
    if (std::isfinite(a)) {
      const double change = a * dt;
      lo = std::max(lo, previous_qdot[i] - change);
      hi = std::min(hi, previous_qdot[i] + change);
      // A previous velocity beyond today's velocity limit: the velocity limit comes first.
      if (lo > hi) lo = hi = std::min(std::max(previous_qdot[i], -v), v);
    }
    lower_[i] = std::max(lo, lowerPositionBound(i, q[i], dt, inverse_dt));
    upper_[i] = std::min(hi, upperPositionBound(i, q[i], dt, inverse_dt));
    if (!(lower_[i] <= upper_[i])) shrinkToNearest(i, lo, hi, q[i], dt);
    if (qdot)
      inside &= static_cast<int>(qdot[i] >= lower_[i]) & static_cast<int>(qdot[i] <= upper_[i]);
  }
  return inside;
}

bool JointVelocityBounds::contains(const double* qdot) const {
  bool inside = true;
  for (Eigen::Index i = 0; i < lower_.size(); ++i)
    inside &= static_cast<int>(qdot[i] >= lower_[i]) & static_cast<int>(qdot[i] <= upper_[i]);
  return inside;
}

LimitKind JointVelocityBounds::kindOf(int i, BoundSide side, const double* q, double dt) const {
  const double bound = side == BoundSide::Upper ? upper_[i] : lower_[i];
  const double inverse_dt = 1.0 / dt;
  const double position = side == BoundSide::Upper ? upperPositionBound(i, q[i], dt, inverse_dt)
                                                   : lowerPositionBound(i, q[i], dt, inverse_dt);
  const double sign = side == BoundSide::Upper ? 1.0 : -1.0;
  // Shrunk to a point outside the position interval (a start outside the limits).
  if (lower_[i] == upper_[i] && !(lowerPositionBound(i, q[i], dt, inverse_dt) <= bound &&
                                  bound <= upperPositionBound(i, q[i], dt, inverse_dt)))
    return LimitKind::Position;
  if (std::isfinite(position) && sign * position <= sign * bound) return LimitKind::Position;
  if (std::isfinite(velocity_limit_[i]) && sign * bound >= velocity_limit_[i])
    return LimitKind::Velocity;
  return has_acceleration_ && std::isfinite(acceleration_limit_[i]) ? LimitKind::Acceleration
                                                                    : LimitKind::Position;
}

void JointVelocityBounds::update() {
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < model_.nv(); ++i) {
    const std::size_t u = static_cast<std::size_t>(i);
    const bool held = held_[u];
    const bool bounded = model_.velocityBounded(i) && position_limits_ && !held;
    const double lower = model_.lowerLimitOfVelocity(i), upper = model_.upperLimitOfVelocity(i);
    const double margin = bounded ? std::min(margin_, 0.5 * (upper - lower)) : 0.0;
    lower_position_[i] = bounded ? lower + margin : -inf;
    upper_position_[i] = bounded ? upper - margin : inf;
    const double v = model_.velocityLimits()[i];
    velocity_limit_[i] = velocity_limits_ && !held && v > 0.0 ? v : inf;
    acceleration_limit_[i] =
        has_acceleration_ && !held ? accelerations_[i] : std::numeric_limits<double>::infinity();
  }
  lower_.setConstant(-inf);
  upper_.setConstant(inf);
}

double JointVelocityBounds::stoppingVelocity(double distance, double a, double dt,
                                             double inverse_dt) {
  if (!std::isfinite(a) || !(distance > 0.0)) return distance * inverse_dt;
  return a * (std::sqrt(dt * dt + 2.0 * distance / a) - dt);
}

double JointVelocityBounds::upperPositionBound(int i, double q, double dt,
                                               double inverse_dt) const {
  return stoppingVelocity(upper_position_[i] - q, acceleration_limit_[i], dt, inverse_dt);
}

double JointVelocityBounds::lowerPositionBound(int i, double q, double dt,
                                               double inverse_dt) const {
  return -stoppingVelocity(q - lower_position_[i], acceleration_limit_[i], dt, inverse_dt);
}

void JointVelocityBounds::shrinkToNearest(int i, double lo, double hi, double q, double dt) {
  const double inverse_dt = 1.0 / dt;
  const double position_hi = upperPositionBound(i, q, dt, inverse_dt);
  const double point = position_hi < lo ? lo : hi;
  lower_[i] = upper_[i] = point;
}

}  // namespace wbik
