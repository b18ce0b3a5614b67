#pragma once
// Signed distance and the two closest points of two placed shapes: > 0 the gap between them,
// < 0 minus the penetration depth (the shortest translation that separates them). Sphere and
// capsule pairs are solved in closed form (segment closest points); pairs with a box or a cylinder
// go through GJK on the cores and, when the cores overlap, EPA. No allocation, finite always.

#include <Eigen/Geometry>
#include <cmath>

#include "wbik/collision/gjk.hpp"
#include "wbik/collision/penetration.hpp"
#include "wbik/collision/segment_closest_points.hpp"
#include "wbik/collision/shape.hpp"
#include "wbik/collision/support.hpp"

namespace wbik::collision {

struct DistanceOptions {
  GjkOptions gjk;
  PenetrationOptions penetration;
};

struct DistanceResult {
  /// Signed distance: distance == normal . (point_b - point_a).
  double distance = 0.0;
  /// Unit, from A toward B: moving B along it increases the distance at rate 1.
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  /// On the surfaces of A and B: the closest points when apart, the deepest points when
  /// penetrating (point_a - point_b = depth * normal).
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero(), point_b = Eigen::Vector3d::Zero();
  /// Bound on |distance - exact|: 0 for sphere and capsule pairs, else the width of the GJK or
  /// EPA bracket when it stopped (<= the tolerances in DistanceOptions unless the iteration or
  /// capacity caps were hit).
  double error_bound = 0.0;
};

namespace detail {

bool isSwept(ShapeType t);

/// A direction from A to B when the cores of two swept shapes meet: across both segments (the
/// shortest way out of a crossing), else across the one segment, else x.
Eigen::Vector3d meetingDirection(const Eigen::Vector3d& axis_a, const Eigen::Vector3d& axis_b);

DistanceResult sweptDistance(const Shape& a, const Eigen::Isometry3d& pose_a, const Shape& b,
                             const Eigen::Isometry3d& pose_b);

}  // namespace detail

/// Signed distance of shape `a` at world pose `pose_a` and `b` at `pose_b`.
DistanceResult distance(const Shape& a, const Eigen::Isometry3d& pose_a, const Shape& b,
                        const Eigen::Isometry3d& pose_b, const DistanceOptions& options = {});

}  // namespace wbik::collision
