#pragma once
// Support maps: the point of a shape's core farthest along a direction, in the shape's frame and
// for a shape placed in the world. GJK and the penetration search see shapes only through these.

#include <Eigen/Geometry>
#include <cmath>

#include "wbik/collision/shape.hpp"

namespace wbik::collision {

namespace detail {
/// +1 for x >= 0, else -1: ties go to the positive side, so that support points are deterministic.
double signOrPlus(double x);
}  // namespace detail

/// The point of `shape`'s core (see shape.hpp) that maximises u . p, in the shape's frame. Any
/// maximiser is valid when several exist (a face along u); u need not be unit, and u = 0 gives a
/// point of the core.
Eigen::Vector3d coreSupport(const Shape& shape, const Eigen::Vector3d& u);

/// A shape with a world pose: what the distance functions take.
struct PlacedShape {
  const Shape& shape;
  const Eigen::Isometry3d& pose;

  /// The world point of the core farthest along the world direction u.
  Eigen::Vector3d coreSupport(const Eigen::Vector3d& u) const;
  /// The support function of the whole shape (core and margin), h(u) = max_{p in shape} u . p
  /// for a unit u.
  double supportValue(const Eigen::Vector3d& u) const;
};

}  // namespace wbik::collision
