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

const char* shapeTypeName(ShapeType type);

class Shape {
 public:
  /// A sphere of radius `radius` (>= 0) about the shape frame's origin.
  static Shape sphere(double radius);
  /// The points within `radius` of the segment of length `length` on the z axis, centred.
  static Shape capsule(double radius, double length);
  /// A box with edge lengths `size` (x, y, z), centred.
  static Shape box(const Eigen::Vector3d& size);
  /// A cylinder of radius `radius` and length `length` along z, centred, with flat ends.
  static Shape cylinder(double radius, double length);

  ShapeType type() const { return type_; }
  /// Sphere, capsule and cylinder radius (0 for a box).
  double radius() const { return radius_; }
  /// Half the length of a capsule's segment or of a cylinder (0 otherwise).
  double halfLength() const { return half_length_; }
  /// Half the edge lengths of a box (0 otherwise).
  const Eigen::Vector3d& halfExtents() const { return half_extents_; }
  /// The radius of the sphere swept over the core: sphere and capsule radius, else 0.
  double margin() const;
  /// The radius of the smallest sphere about the shape frame's origin holding the shape.
  double boundingRadius() const;

 private:
  Shape(ShapeType type, double radius, double half_length, const Eigen::Vector3d& half_extents);

  static void check(double value, const char* what);

  ShapeType type_;
  double radius_;
  double half_length_;
  Eigen::Vector3d half_extents_;
};

}  // namespace wbik::collision
