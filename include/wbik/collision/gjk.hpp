#pragma once
// GJK (Gilbert, Johnson, Keerthi 1988) on the cores of two shapes: the distance between two
// convex sets from their support maps, with the two closest points. Each iteration brackets the
// distance, v . w / |v| <= d <= |v| (v the current closest point of the simplex in the Minkowski
// difference A - B, w the support point of A - B along -v), and the loop stops when the bracket is
// narrower than the tolerance: the result is certified, not estimated. Fixed-size, no allocation.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>

#include "wbik/collision/support.hpp"

namespace wbik::collision {

/// A vertex of a simplex in A - B with the points of A and B it came from (w = a - b).
struct SupportVertex {
  Eigen::Vector3d w = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero(),
                  b = Eigen::Vector3d::Zero();
};

/// Up to four vertices of A - B and the barycentric weights of the simplex's closest point to the
/// origin (all > 0 after a reduction).
struct Simplex {
  std::array<SupportVertex, 4> vertex;
  std::array<double, 4> weight{};
  int size = 0;
};

struct GjkOptions {
  /// The distance is returned once known to within this (metres): |d - distance| <= tolerance.
  double tolerance = 1e-9;
  /// Below this the cores count as overlapping (the penetration search takes over).
  double overlap_distance = 1e-10;
  int max_iterations = 128;
};

struct GjkResult {
  bool overlapping = false;  // the cores intersect (to within overlap_distance)
  bool converged = false;    // separated and the bracket closed to the tolerance
  double distance = 0.0;     // |v|, an upper bound of the true distance
  double gap = 0.0;          // |v| - v . w / |v|: how far the true distance may be below
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero(), point_b = Eigen::Vector3d::Zero();
  Simplex simplex;
  int iterations = 0;
};

namespace detail {

/// The support point of A - B along u, with its parts.
SupportVertex differenceSupport(const PlacedShape& a, const PlacedShape& b,
                                const Eigen::Vector3d& u);

void setSimplex(Simplex& s, std::initializer_list<std::pair<const SupportVertex*, double>> in);

/// Reduces a segment simplex to the face nearest the origin; returns that point.
Eigen::Vector3d closestOnSegment(Simplex& s);

/// Closest point of triangle (A, B, C) to the origin by its Voronoi regions; reduces s to the
/// vertices of the feature it lies on. A degenerate (flat) triangle falls back to its edges.
Eigen::Vector3d closestOnTriangle(Simplex& s);

/// Closest point of tetrahedron s to the origin: the nearest of the faces the origin is outside
/// of (or all faces of a flat tetrahedron); s.size stays 4 when the origin is inside.
Eigen::Vector3d closestOnTetrahedron(Simplex& s);

Eigen::Vector3d closestOnSimplex(Simplex& s);

}  // namespace detail

/// The distance between the cores of `a` and `b` (margins are not subtracted here).
GjkResult gjkDistance(const PlacedShape& a, const PlacedShape& b, const GjkOptions& options = {});

}  // namespace wbik::collision
