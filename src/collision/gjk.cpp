#include "wbik/collision/gjk.hpp"

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>

#include "wbik/collision/support.hpp"

namespace wbik {

namespace collision {

namespace detail {

SupportVertex differenceSupport(const PlacedShape& a, const PlacedShape& b,
                                const Eigen::Vector3d& u) {
  SupportVertex s;
  s.a = a.coreSupport(u);
  s.b = b.coreSupport(-u);
  s.w = s.a - s.b;
  return s;
}

void setSimplex(Simplex& s, std::initializer_list<std::pair<const SupportVertex*, double>> in) {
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

Eigen::Vector3d closestOnSegment(Simplex& s) {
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

Eigen::Vector3d closestOnTriangle(Simplex& s) {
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

Eigen::Vector3d closestOnTetrahedron(Simplex& s) {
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

Eigen::Vector3d closestOnSimplex(Simplex& s) {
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

GjkResult gjkDistance(const PlacedShape& a, const PlacedShape& b, const GjkOptions& options) {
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

}  // namespace collision
}  // namespace wbik
