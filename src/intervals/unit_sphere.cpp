#include "wbik/intervals/unit_sphere.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "wbik/detail/atan2.hpp"
#include "wbik/detail/sincos.hpp"

namespace wbik {

namespace unit_sphere {

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return detail::atan2(a.cross(b).norm(), a.dot(b));
}

Eigen::Vector3d rotateAbout(const Eigen::Vector3d& axis, double s, double c,
                            const Eigen::Vector3d& v) {
  return c * v + s * axis.cross(v) + ((1.0 - c) * axis.dot(v)) * axis;
}

Eigen::Vector3d rotateAbout(const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& v) {
  double s = 0.0, c = 1.0;
  detail::sinCosScalar(angle, s, c);
  return rotateAbout(axis, s, c, v);
}

Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& u) {
  Eigen::Index least;
  u.cwiseAbs().minCoeff(&least);
  return u.cross(Eigen::Vector3d::Unit(least)).normalized();
}

Eigen::Vector3d renormalized(const Eigen::Vector3d& v) {
  return (1.5 - 0.5 * v.squaredNorm()) * v;
}

Eigen::Vector3d greatCircleStep(const Eigen::Vector3d& a, const Eigen::Vector3d& step) {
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

Eigen::Vector3d rotateMinimally(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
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
