#pragma once
// Exact motions of unit axes on the unit sphere, used by the cone interval (eq. 11-13): finite
// rotations instead of the paper's first-order updates, so axes stay unit and angles stay exact.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "wbik/detail/atan2.hpp"
#include "wbik/detail/sincos.hpp"

namespace wbik {
namespace unit_sphere {

constexpr double kPi = 3.14159265358979323846;

/// Angle in [0, pi] between two unit vectors; atan2 keeps it accurate near 0 and pi.
inline double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return detail::atan2(a.cross(b).norm(), a.dot(b));
}

/// Rotation of `v` about the unit `axis` by the angle of sine s and cosine c (Rodrigues).
inline Eigen::Vector3d rotateAbout(const Eigen::Vector3d& axis, double s, double c,
                                   const Eigen::Vector3d& v) {
  return c * v + s * axis.cross(v) + ((1.0 - c) * axis.dot(v)) * axis;
}

/// Rotation of `v` about the unit `axis` by `angle`.
inline Eigen::Vector3d rotateAbout(const Eigen::Vector3d& axis, double angle,
                                   const Eigen::Vector3d& v) {
  double s = 0.0, c = 1.0;
  detail::sinCosScalar(angle, s, c);
  return rotateAbout(axis, s, c, v);
}

/// A unit vector perpendicular to the unit `u`, built from the axis least aligned with it.
inline Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& u) {
  Eigen::Index least;
  u.cwiseAbs().minCoeff(&least);
  return u.cross(Eigen::Vector3d::Unit(least)).normalized();
}

/// `v` scaled to unit length, for a `v` whose length is 1 up to rounding: one Newton step for
/// 1 / |v| from 1, which leaves an error of the order of the square of v's, with no square root
/// or division in the chain of dependent operations.
inline Eigen::Vector3d renormalized(const Eigen::Vector3d& v) {
  return (1.5 - 0.5 * v.squaredNorm()) * v;
}

/// The unit `a` moved along the great circle in the direction of the tangent `step` (step . a = 0)
/// by the angle |step|: the exact counterpart of a + step. Steps up to pi/4 take cos |step| and
/// sin |step| / |step| from |step|^2 alone.
inline Eigen::Vector3d greatCircleStep(const Eigen::Vector3d& a, const Eigen::Vector3d& step) {
  const double z = step.squaredNorm();
  if (z == 0.0) return a;
  double c = 1.0, sinc = 1.0;
  if (z <= (0.25 * kPi) * (0.25 * kPi)) {
    detail::cosAndSinc(z, c, sinc);
  } else {
    const double angle = std::sqrt(z);
    double s = 0.0;
    detail::sinCosScalar(angle, s, c);
    sinc = s / angle;
  }
  return renormalized(c * a + sinc * step);
}

/// `v` turned by the smallest rotation that takes the unit `from` to the unit `to`: about
/// from x to by their angle, or by pi about some perpendicular axis when they are opposite.
inline Eigen::Vector3d rotateMinimally(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                       const Eigen::Vector3d& v) {
  const Eigen::Vector3d axis = from.cross(to);
  const double sine = axis.norm(), cosine = from.dot(to);
  // Below this the axis' direction is rounding noise: parallel (identity) or opposite.
  if (sine < 1e-200) return cosine > 0.0 ? v : rotateAbout(anyPerpendicular(from), kPi, v);
  // The axis is perpendicular to `from` up to rounding; re-projecting keeps from -> to exact.
  const Eigen::Vector3d unit_axis = (axis - axis.dot(from) * from).normalized();
  return rotateAbout(unit_axis, detail::atan2(sine, cosine), v);
}

}  // namespace unit_sphere
}  // namespace wbik
