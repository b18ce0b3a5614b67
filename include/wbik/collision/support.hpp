#pragma once
// Support maps: the point of a shape's core farthest along a direction, in the shape's frame and
// for a shape placed in the world. GJK and the penetration search see shapes only through these.

#include <Eigen/Geometry>
#include <cmath>

#include "wbik/collision/shape.hpp"

namespace wbik::collision {

namespace detail {
/// +1 for x >= 0, else -1: ties go to the positive side, so that support points are deterministic.
inline double signOrPlus(double x) {
  return x >= 0.0 ? 1.0 : -1.0;
}
}  // namespace detail

/// The point of `shape`'s core (see shape.hpp) that maximises u . p, in the shape's frame. Any
/// maximiser is valid when several exist (a face along u); u need not be unit, and u = 0 gives a
/// point of the core.
inline Eigen::Vector3d coreSupport(const Shape& shape, const Eigen::Vector3d& u) {
  switch (shape.type()) {
    case ShapeType::Sphere:
      return Eigen::Vector3d::Zero();
    case ShapeType::Capsule:
      return {0.0, 0.0, detail::signOrPlus(u.z()) * shape.halfLength()};
    case ShapeType::Box: {
      const Eigen::Vector3d& e = shape.halfExtents();
      return {detail::signOrPlus(u.x()) * e.x(), detail::signOrPlus(u.y()) * e.y(),
              detail::signOrPlus(u.z()) * e.z()};
    }
    case ShapeType::Cylinder: {
      const double radial = std::hypot(u.x(), u.y());
      const double scale = radial > 0.0 ? shape.radius() / radial : 0.0;
      return {scale * u.x(), scale * u.y(), detail::signOrPlus(u.z()) * shape.halfLength()};
    }
  }
  return Eigen::Vector3d::Zero();
}

/// A shape with a world pose: what the distance functions take.
struct PlacedShape {
  const Shape& shape;
  const Eigen::Isometry3d& pose;

  /// The world point of the core farthest along the world direction u.
  Eigen::Vector3d coreSupport(const Eigen::Vector3d& u) const {
    const Eigen::Vector3d local_u = pose.linear().transpose() * u;
    return pose * collision::coreSupport(shape, local_u);
  }
  /// The support function of the whole shape (core and margin), h(u) = max_{p in shape} u . p
  /// for a unit u.
  double supportValue(const Eigen::Vector3d& u) const {
    return u.dot(coreSupport(u)) + shape.margin() * u.norm();
  }
};

}  // namespace wbik::collision
