#pragma once
// The convex primitives collision checking works with. Each is a "core" (a point, a segment, a
// box or a flat-ended cylinder) swept by a sphere of radius `margin()`: spheres and capsules are a
// point and a segment with their radius as margin, boxes and cylinders have margin 0. Distances
// are found between the cores and the margins subtracted, which is exact for the swept shapes.
// Axes: a capsule's and a cylinder's axis is the shape frame's z axis (as in URDF), centred.

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>

namespace wbik::collision {

enum class ShapeType { Sphere, Capsule, Box, Cylinder };

inline const char* shapeTypeName(ShapeType type) {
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

class Shape {
 public:
  /// A sphere of radius `radius` (>= 0) about the shape frame's origin.
  static Shape sphere(double radius) {
    check(radius, "sphere radius");
    return Shape(ShapeType::Sphere, radius, 0.0, Eigen::Vector3d::Zero());
  }
  /// The points within `radius` of the segment of length `length` on the z axis, centred.
  static Shape capsule(double radius, double length) {
    check(radius, "capsule radius");
    check(length, "capsule length");
    return Shape(ShapeType::Capsule, radius, 0.5 * length, Eigen::Vector3d::Zero());
  }
  /// A box with edge lengths `size` (x, y, z), centred.
  static Shape box(const Eigen::Vector3d& size) {
    for (int i = 0; i < 3; ++i)
      check(size[i], "box size");
    return Shape(ShapeType::Box, 0.0, 0.0, 0.5 * size);
  }
  /// A cylinder of radius `radius` and length `length` along z, centred, with flat ends.
  static Shape cylinder(double radius, double length) {
    check(radius, "cylinder radius");
    check(length, "cylinder length");
    return Shape(ShapeType::Cylinder, radius, 0.5 * length, Eigen::Vector3d::Zero());
  }

  ShapeType type() const { return type_; }
  /// Sphere, capsule and cylinder radius (0 for a box).
  double radius() const { return radius_; }
  /// Half the length of a capsule's segment or of a cylinder (0 otherwise).
  double halfLength() const { return half_length_; }
  /// Half the edge lengths of a box (0 otherwise).
  const Eigen::Vector3d& halfExtents() const { return half_extents_; }
  /// The radius of the sphere swept over the core: sphere and capsule radius, else 0.
  double margin() const {
    return type_ == ShapeType::Sphere || type_ == ShapeType::Capsule ? radius_ : 0.0;
  }
  /// The radius of the smallest sphere about the shape frame's origin holding the shape.
  double boundingRadius() const {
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

 private:
  Shape(ShapeType type, double radius, double half_length, const Eigen::Vector3d& half_extents)
      : type_(type), radius_(radius), half_length_(half_length), half_extents_(half_extents) {}

  static void check(double value, const char* what) {
    if (!std::isfinite(value) || value < 0.0)
      throw std::invalid_argument(std::string("collision shape: ") + what +
                                  " must be finite and >= 0, got " + std::to_string(value));
  }

  ShapeType type_;
  double radius_;
  double half_length_;
  Eigen::Vector3d half_extents_;
};

}  // namespace wbik::collision
