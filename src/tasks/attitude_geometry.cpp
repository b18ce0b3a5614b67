#include "wbik/tasks/attitude_geometry.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

#include "wbik/data.hpp"
#include "wbik/model.hpp"

namespace wbik {

namespace attitude_detail {

Eigen::Vector3d unitOrThrow(const Eigen::Vector3d& v, const std::string& what) {
  const double n = v.norm();
  if (!v.allFinite() || n < 1e-12)
    throw std::invalid_argument(what + " must be finite and non-zero");
  return v / n;
}

double wrapAngle(double angle) {
  constexpr double kPi = 3.14159265358979323846;
  if (angle > -kPi && angle <= kPi) return angle;
  double wrapped = std::remainder(angle, 2.0 * kPi);  // in [-pi, pi]
  if (wrapped <= -kPi) wrapped += 2.0 * kPi;
  return wrapped;
}

Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& v) {
  Eigen::Index k;
  v.cwiseAbs().minCoeff(&k);
  return v.cross(Eigen::Vector3d::Unit(k)).normalized();
}

bool perpendicularPart(const Eigen::Vector3d& candidate, const Eigen::Vector3d& axis,
                       double min_norm, Eigen::Vector3d& out) {
  const Eigen::Vector3d p = candidate - candidate.dot(axis) * axis;
  const double n = p.norm();
  if (!(n >= min_norm) || !std::isfinite(n)) return false;
  out = p / n;
  return true;
}

Eigen::Vector3d carriedAlong(const Eigen::Vector3d& v, const Eigen::Vector3d& from,
                             const Eigen::Vector3d& to) {
  const double c = from.dot(to);
  if (!(c > -1.0 + 1e-9)) return v;
  const Eigen::Vector3d k = from.cross(to);
  const Eigen::Vector3d kv = k.cross(v);
  return v + kv + k.cross(kv) / (1.0 + c);
}

Eigen::Vector3d continuedPerpendicular(const Eigen::Vector3d& previous,
                                       const Eigen::Vector3d& previous_axis,
                                       const Eigen::Vector3d& axis) {
  Eigen::Vector3d out;
  if (perpendicularPart(carriedAlong(previous, previous_axis, axis), axis, 1e-6, out)) return out;
  return anyPerpendicular(axis);
}

Eigen::Vector3d ResolvedAxis::world(const Data& data) const {
  if (frame < 0) return axis;
  return data.frame_pose[static_cast<std::size_t>(frame)].linear() * axis;
}

ResolvedAxis resolve(const Model& model, const FrameAxis& fa, const std::string& what) {
  ResolvedAxis r;
  r.frame = fa.frame.empty() ? -1 : model.frameIndex(fa.frame);
  r.axis = unitOrThrow(fa.axis, what);
  return r;
}

}  // namespace attitude_detail
}  // namespace wbik
