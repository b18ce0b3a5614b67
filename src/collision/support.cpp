#include "wbik/collision/support.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "wbik/collision/shape.hpp"

namespace wbik {

namespace collision {

namespace detail {

double signOrPlus(double x) {
  return x >= 0.0 ? 1.0 : -1.0;
}

}  // namespace detail

Eigen::Vector3d coreSupport(const Shape& shape, const Eigen::Vector3d& u) {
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

Eigen::Vector3d PlacedShape::coreSupport(const Eigen::Vector3d& u) const {
  const Eigen::Vector3d local_u = pose.linear().transpose() * u;
  return pose * collision::coreSupport(shape, local_u);
}

double PlacedShape::supportValue(const Eigen::Vector3d& u) const {
  return u.dot(coreSupport(u)) + shape.margin() * u.norm();
}

}  // namespace collision
}  // namespace wbik
