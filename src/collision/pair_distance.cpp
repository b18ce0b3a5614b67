#include "wbik/collision/pair_distance.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "wbik/collision/gjk.hpp"
#include "wbik/collision/penetration.hpp"
#include "wbik/collision/segment_closest_points.hpp"
#include "wbik/collision/shape.hpp"
#include "wbik/collision/support.hpp"

namespace wbik {

namespace collision {

namespace detail {

bool isSwept(ShapeType t) {
  return t == ShapeType::Sphere || t == ShapeType::Capsule;
}

Eigen::Vector3d meetingDirection(const Eigen::Vector3d& axis_a, const Eigen::Vector3d& axis_b) {
  const Eigen::Vector3d across = axis_a.cross(axis_b);
  if (across.squaredNorm() > 1e-20 * axis_a.squaredNorm() * axis_b.squaredNorm() &&
      across.squaredNorm() > 0.0)
    return across.normalized();
  const Eigen::Vector3d& axis = axis_a.squaredNorm() >= axis_b.squaredNorm() ? axis_a : axis_b;
  if (axis.squaredNorm() > 0.0) return anyOrthogonal(axis);
  return Eigen::Vector3d::UnitX();
}

DistanceResult sweptDistance(const Shape& a, const Eigen::Isometry3d& pose_a, const Shape& b,
                             const Eigen::Isometry3d& pose_b) {
  const Eigen::Vector3d axis_a = pose_a.linear().col(2) * a.halfLength();
  const Eigen::Vector3d axis_b = pose_b.linear().col(2) * b.halfLength();
  const Eigen::Vector3d& ca = pose_a.translation();
  const Eigen::Vector3d& cb = pose_b.translation();
  const SegmentClosestPoints c =
      segmentClosestPoints(ca - axis_a, ca + axis_a, cb - axis_b, cb + axis_b);
  DistanceResult r;
  const Eigen::Vector3d between = c.on_second - c.on_first;
  const double core_distance = between.norm();
  const double scale = a.boundingRadius() + b.boundingRadius() + (cb - ca).norm();
  r.normal = core_distance > 1e-15 * scale && core_distance > 0.0
                 ? Eigen::Vector3d(between / core_distance)
                 : meetingDirection(axis_a, axis_b);
  r.distance = core_distance - a.radius() - b.radius();
  r.point_a = c.on_first + a.radius() * r.normal;
  r.point_b = c.on_second - b.radius() * r.normal;
  return r;
}

}  // namespace detail

DistanceResult distance(const Shape& a, const Eigen::Isometry3d& pose_a, const Shape& b,
                        const Eigen::Isometry3d& pose_b, const DistanceOptions& options) {
  if (detail::isSwept(a.type()) && detail::isSwept(b.type()))
    return detail::sweptDistance(a, pose_a, b, pose_b);
  const PlacedShape pa{a, pose_a}, pb{b, pose_b};
  const GjkResult gjk = gjkDistance(pa, pb, options.gjk);
  DistanceResult r;
  const double ma = a.margin(), mb = b.margin();
  if (!gjk.overlapping) {
    const Eigen::Vector3d between = gjk.point_b - gjk.point_a;
    const double core_distance = between.norm();
    r.normal =
        core_distance > 0.0 ? Eigen::Vector3d(between / core_distance) : Eigen::Vector3d::UnitX();
    r.distance = core_distance - ma - mb;
    r.point_a = gjk.point_a + ma * r.normal;
    r.point_b = gjk.point_b - mb * r.normal;
    r.error_bound = gjk.gap;
    return r;
  }
  const PenetrationResult p = penetration(pa, pb, gjk, options.penetration);
  r.normal = p.normal;
  r.distance = -p.depth - ma - mb;
  r.point_a = p.point_a + ma * r.normal;
  r.point_b = p.point_b - mb * r.normal;
  r.error_bound = p.gap;
  return r;
}

}  // namespace collision
}  // namespace wbik
