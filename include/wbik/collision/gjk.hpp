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
inline SupportVertex differenceSupport(const PlacedShape& a, const PlacedShape& b,
                                       const Eigen::Vector3d& u) {
  SupportVertex s;
  s.a = a.coreSupport(u);
  s.b = b.coreSupport(-u);
  s.w = s.a - s.b;
  return s;
}

inline void setSimplex(Simplex& s,
                       std::initializer_list<std::pair<const SupportVertex*, double>> in) {
  int i = 0;
  std::array<SupportVertex, 4> copy;
  for (const auto& [v, w] : in) {
    copy[static_cast<std::size_t>(i)] = *v;
    s.weight[static_cast<std::size_t>(i)] = w;
    ++i;
  }
  for (int k = 0; k < i; ++k)
    s.vertex[static_cast<std::size_t>(k)] = copy[static_cast<std::size_t>(k)];
  s.size = i;
}

/// Reduces a segment simplex to the face nearest the origin; returns that point.
inline Eigen::Vector3d closestOnSegment(Simplex& s) {
  const SupportVertex A = s.vertex[0], B = s.vertex[1];
  const Eigen::Vector3d ab = B.w - A.w;
  const double ab2 = ab.squaredNorm();
  const double t = ab2 > 0.0 ? -A.w.dot(ab) / ab2 : 0.0;
  if (t <= 0.0) {
    setSimplex(s, {{&A, 1.0}});
    return A.w;
  }
  if (t >= 1.0) {
    setSimplex(s, {{&B, 1.0}});
    return B.w;
  }
  setSimplex(s, {{&A, 1.0 - t}, {&B, t}});
  return A.w + t * ab;
}

/// Closest point of triangle (A, B, C) to the origin by its Voronoi regions; reduces s to the
/// vertices of the feature it lies on. A degenerate (flat) triangle falls back to its edges.
inline Eigen::Vector3d closestOnTriangle(Simplex& s) {
  const SupportVertex A = s.vertex[0], B = s.vertex[1], C = s.vertex[2];
  const Eigen::Vector3d ab = B.w - A.w, ac = C.w - A.w;
  const double d1 = -ab.dot(A.w), d2 = -ac.dot(A.w);
  if (d1 <= 0.0 && d2 <= 0.0) {
    setSimplex(s, {{&A, 1.0}});
    return A.w;
  }
  const double d3 = -ab.dot(B.w), d4 = -ac.dot(B.w);
  if (d3 >= 0.0 && d4 <= d3) {
    setSimplex(s, {{&B, 1.0}});
    return B.w;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 - d3 > 0.0 ? d1 / (d1 - d3) : 0.0;
    setSimplex(s, {{&A, 1.0 - v}, {&B, v}});
    return A.w + v * ab;
  }
  const double d5 = -ab.dot(C.w), d6 = -ac.dot(C.w);
  if (d6 >= 0.0 && d5 <= d6) {
    setSimplex(s, {{&C, 1.0}});
    return C.w;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 - d6 > 0.0 ? d2 / (d2 - d6) : 0.0;
    setSimplex(s, {{&A, 1.0 - w}, {&C, w}});
    return A.w + w * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    const double den = (d4 - d3) + (d5 - d6);
    const double w = den > 0.0 ? (d4 - d3) / den : 0.0;
    setSimplex(s, {{&B, 1.0 - w}, {&C, w}});
    return B.w + w * (C.w - B.w);
  }
  const double sum = va + vb + vc;  // |ab x ac|^2
  if (!(sum > 1e-24 * ab.squaredNorm() * ac.squaredNorm())) {
    // Flat triangle: the nearest of its three edges.
    Simplex best;
    Eigen::Vector3d best_point;
    double best_norm = std::numeric_limits<double>::infinity();
    const SupportVertex* edges[3][2] = {{&A, &B}, {&A, &C}, {&B, &C}};
    for (auto& e : edges) {
      Simplex edge;
      setSimplex(edge, {{e[0], 0.5}, {e[1], 0.5}});
      const Eigen::Vector3d p = closestOnSegment(edge);
      if (p.squaredNorm() < best_norm) {
        best_norm = p.squaredNorm();
        best = edge;
        best_point = p;
      }
    }
    s = best;
    return best_point;
  }
  const double v = vb / sum, w = vc / sum;
  s.weight = {1.0 - v - w, v, w, 0.0};
  return A.w + v * ab + w * ac;
}

/// Closest point of tetrahedron s to the origin: the nearest of the faces the origin is outside
/// of (or all faces of a flat tetrahedron); s.size stays 4 when the origin is inside.
inline Eigen::Vector3d closestOnTetrahedron(Simplex& s) {
  const std::array<SupportVertex, 4> V = s.vertex;
  // Face (i, j, k) with the opposite vertex l.
  static constexpr int faces[4][4] = {{0, 1, 2, 3}, {0, 3, 1, 2}, {0, 2, 3, 1}, {1, 3, 2, 0}};
  bool any_outside = false;
  Simplex best;
  Eigen::Vector3d best_point = Eigen::Vector3d::Zero();
  double best_norm = std::numeric_limits<double>::infinity();
  for (const auto& f : faces) {
    const Eigen::Vector3d& a = V[static_cast<std::size_t>(f[0])].w;
    const Eigen::Vector3d n =
        (V[static_cast<std::size_t>(f[1])].w - a).cross(V[static_cast<std::size_t>(f[2])].w - a);
    const double side_origin = -n.dot(a);
    const double side_opposite = n.dot(V[static_cast<std::size_t>(f[3])].w - a);
    const double scale = n.norm() * (V[static_cast<std::size_t>(f[3])].w - a).norm();
    const bool flat = std::abs(side_opposite) <= 1e-12 * scale;
    if (!flat && side_origin * side_opposite >= 0.0) continue;  // origin on the inner side
    any_outside = true;
    Simplex face;
    setSimplex(face, {{&V[static_cast<std::size_t>(f[0])], 0.0},
                      {&V[static_cast<std::size_t>(f[1])], 0.0},
                      {&V[static_cast<std::size_t>(f[2])], 0.0}});
    const Eigen::Vector3d p = closestOnTriangle(face);
    if (p.squaredNorm() < best_norm) {
      best_norm = p.squaredNorm();
      best = face;
      best_point = p;
    }
  }
  if (!any_outside) return Eigen::Vector3d::Zero();  // inside: size stays 4
  s = best;
  return best_point;
}

inline Eigen::Vector3d closestOnSimplex(Simplex& s) {
  switch (s.size) {
    case 1:
      s.weight[0] = 1.0;
      return s.vertex[0].w;
    case 2:
      return closestOnSegment(s);
    case 3:
      return closestOnTriangle(s);
    default:
      return closestOnTetrahedron(s);
  }
}

}  // namespace detail

/// The distance between the cores of `a` and `b` (margins are not subtracted here).
inline GjkResult gjkDistance(const PlacedShape& a, const PlacedShape& b,
                             const GjkOptions& options = {}) {
  GjkResult result;
  Simplex& s = result.simplex;
  // The frames' origins are points of every core: a start that needs no support call.
  Eigen::Vector3d direction = b.pose.translation() - a.pose.translation();
  if (direction.squaredNorm() == 0.0) direction = Eigen::Vector3d::UnitX();
  s.vertex[0] = detail::differenceSupport(a, b, -direction);
  s.weight[0] = 1.0;
  s.size = 1;
  Eigen::Vector3d v = s.vertex[0].w;
  const double overlap2 = options.overlap_distance * options.overlap_distance;
  for (result.iterations = 0; result.iterations < options.max_iterations; ++result.iterations) {
    const double vv = v.squaredNorm();
    if (vv <= overlap2) {
      result.overlapping = true;
      break;
    }
    const double norm_v = std::sqrt(vv);
    const SupportVertex w = detail::differenceSupport(a, b, -v);
    const double gap = norm_v - v.dot(w.w) / norm_v;
    result.gap = gap;
    if (gap <= options.tolerance) {
      result.converged = true;
      break;
    }
    bool repeated = false;
    for (int i = 0; i < s.size; ++i)
      repeated = repeated || (s.vertex[static_cast<std::size_t>(i)].w - w.w).squaredNorm() == 0.0;
    if (repeated) break;  // no new support point: v is as close as rounding allows
    const Simplex before = s;
    s.vertex[static_cast<std::size_t>(s.size)] = w;
    ++s.size;
    const Eigen::Vector3d next = detail::closestOnSimplex(s);
    if (s.size == 4) {  // the origin is inside the tetrahedron
      result.overlapping = true;
      v.setZero();
      break;
    }
    if (next.squaredNorm() >= vv) {  // rounding stalls the descent: keep the last simplex
      s = before;
      break;
    }
    v = next;
  }
  result.distance = v.norm();
  result.point_a.setZero();
  result.point_b.setZero();
  for (int i = 0; i < s.size; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    result.point_a += s.weight[k] * s.vertex[k].a;
    result.point_b += s.weight[k] * s.vertex[k].b;
  }
  return result;
}

}  // namespace wbik::collision
