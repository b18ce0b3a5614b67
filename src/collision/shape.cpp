#include "wbik/collision/shape.hpp"

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>

namespace wbik {

namespace collision {

const char* shapeTypeName(ShapeType type) {
  switch (type) {
    case ShapeType::Sphere:
      return "sphere";
    case ShapeType::Capsule:
      return "capsule";
    case ShapeType::Box:
      return "box";
    case ShapeType::Cylinder:
      return "cylinder";
  }
  return "unknown";
}

Shape Shape::sphere(double radius) {
  check(radius, "sphere radius");
  return Shape(ShapeType::Sphere, radius, 0.0, Eigen::Vector3d::Zero());
}

Shape Shape::capsule(double radius, double length) {
  check(radius, "capsule radius");
  check(length, "capsule length");
  return Shape(ShapeType::Capsule, radius, 0.5 * length, Eigen::Vector3d::Zero());
}

Shape Shape::box(const Eigen::Vector3d& size) {
  for (int i = 0; i < 3; ++i)
    check(size[i], "box size");
  return Shape(ShapeType::Box, 0.0, 0.0, 0.5 * size);
}

Shape Shape::cylinder(double radius, double length) {
  check(radius, "cylinder radius");
  check(length, "cylinder length");
  return Shape(ShapeType::Cylinder, radius, 0.5 * length, Eigen::Vector3d::Zero());
}

double Shape::margin() const {
  return type_ == ShapeType::Sphere || type_ == ShapeType::Capsule ? radius_ : 0.0;
}

double Shape::boundingRadius() const {
  switch (type_) {
    case ShapeType::Sphere:
      return radius_;
    case ShapeType::Capsule:
      return half_length_ + radius_;
    case ShapeType::Box:
      return half_extents_.norm();
    case ShapeType::Cylinder:
      return std::hypot(radius_, half_length_);
  }
  return 0.0;
}

Shape::Shape(ShapeType type, double radius, double half_length, const Eigen::Vector3d& half_extents)
    : type_(type), radius_(radius), half_length_(half_length), half_extents_(half_extents) {}

void Shape::check(double value, const char* what) {
  if (!std::isfinite(value) || value < 0.0)
    throw std::invalid_argument(std::string("collision shape: ") + what +
                                " must be finite and >= 0, got " + std::to_string(value));
}

}  // namespace collision
}  // namespace wbik
