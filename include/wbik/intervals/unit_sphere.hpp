#pragma once
// Exact motions of unit axes on the unit sphere, used by the cone interval (eq. 11-13): finite
// rotations instead of the paper's first-order updates, so axes stay unit and angles stay exact.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace wbik {
namespace unit_sphere {

constexpr double kPi = 3.14159265358979323846;

/// Angle in [0, pi] between two unit vectors; atan2 keeps it accurate near 0 and pi.
double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// Rotation of `v` about the unit `axis` by the angle of sine s and cosine c (Rodrigues).
Eigen::Vector3d rotateAbout(const Eigen::Vector3d& axis, double s, double c,
                            const Eigen::Vector3d& v);

/// Rotation of `v` about the unit `axis` by `angle`.
Eigen::Vector3d rotateAbout(const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& v);

/// A unit vector perpendicular to the unit `u`, built from the axis least aligned with it.
Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& u);

/// `v` scaled to unit length, for a `v` whose length is 1 up to rounding: one Newton step for
/// 1 / |v| from 1, which leaves an error of the order of the square of v's, with no square root
/// or division in the chain of dependent operations.
Eigen::Vector3d renormalized(const Eigen::Vector3d& v);

/// The unit `a` moved along the great circle in the direction of the tangent `step` (step . a = 0)
/// by the angle |step|: the exact counterpart of a + step. Steps up to pi/4 take cos |step| and
/// sin |step| / |step| from |step|^2 alone.
Eigen::Vector3d greatCircleStep(const Eigen::Vector3d& a, const Eigen::Vector3d& step);

/// `v` turned by the smallest rotation that takes the unit `from` to the unit `to`: about
/// from x to by their angle, or by pi about some perpendicular axis when they are opposite.
Eigen::Vector3d rotateMinimally(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                const Eigen::Vector3d& v);

}  // namespace unit_sphere
}  // namespace wbik
