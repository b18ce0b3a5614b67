#include "wbik/collision/penetration.hpp"

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>

#include "wbik/collision/gjk.hpp"

namespace wbik {

namespace collision {

namespace detail {

int ExpandingPolytope::addVertex(const SupportVertex& s) {
  vertex_[static_cast<std::size_t>(num_vertices_)] = s;
  return num_vertices_++;
}

bool ExpandingPolytope::full() const {
  return num_vertices_ >= kMaxVertices || num_faces_ + 64 > kMaxFaces;
}

bool ExpandingPolytope::addFace(int i, int j, int k) {
  const Eigen::Vector3d& a = vertex(i).w;
  Eigen::Vector3d n = (vertex(j).w - a).cross(vertex(k).w - a);
  const double length = n.norm();
  Face& f = face_[static_cast<std::size_t>(num_faces_++)];
  f.alive = true;
  f.v = {i, j, k};
  if (!(length > 0.0)) {
    f.normal = Eigen::Vector3d::UnitX();
    f.distance = std::numeric_limits<double>::infinity();  // never the nearest
    return false;
  }
  n /= length;
  if (n.dot(a - interior_) < 0.0) {
    n = -n;
    std::swap(f.v[1], f.v[2]);
  }
  f.normal = n;
  f.distance = n.dot(a);
  return true;
}

int ExpandingPolytope::nearestFace() const {
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int i = 0; i < num_faces_; ++i) {
    const Face& f = face_[static_cast<std::size_t>(i)];
    if (f.alive && f.distance < best_distance) {
      best_distance = f.distance;
      best = i;
    }
  }
  return best;
}

void ExpandingPolytope::expand(const SupportVertex& w) {
  const int iw = addVertex(w);
  num_edges_ = 0;
  for (int i = 0; i < num_faces_; ++i) {
    Face& f = face_[static_cast<std::size_t>(i)];
    if (!f.alive) continue;
    const double tol = 1e-12 * (1.0 + std::abs(f.distance));
    // A face without area (distance infinite) has no side to be seen from: it stays.
    if (f.distance == std::numeric_limits<double>::infinity() ||
        f.normal.dot(w.w - vertex(f.v[0]).w) <= tol)
      continue;
    f.alive = false;
    for (int e = 0; e < 3; ++e)
      addHorizonEdge(f.v[static_cast<std::size_t>(e)], f.v[static_cast<std::size_t>((e + 1) % 3)]);
  }
  for (int e = 0; e < num_edges_; ++e) {
    const auto& edge = edge_[static_cast<std::size_t>(e)];
    if (edge[0] >= 0) addFace(edge[0], edge[1], iw);
  }
  compact();
}

void ExpandingPolytope::addHorizonEdge(int from, int to) {
  for (int e = 0; e < num_edges_; ++e) {
    auto& edge = edge_[static_cast<std::size_t>(e)];
    if (edge[0] == to && edge[1] == from) {
      edge = {-1, -1};
      return;
    }
  }
  edge_[static_cast<std::size_t>(num_edges_++)] = {from, to};
}

void ExpandingPolytope::compact() {
  int n = 0;
  for (int i = 0; i < num_faces_; ++i)
    if (face_[static_cast<std::size_t>(i)].alive)
      face_[static_cast<std::size_t>(n++)] = face_[static_cast<std::size_t>(i)];
  num_faces_ = n;
}

Eigen::Vector3d anyOrthogonal(const Eigen::Vector3d& d) {
  Eigen::Index k;
  d.cwiseAbs().minCoeff(&k);
  return d.cross(Eigen::Vector3d::Unit(k)).normalized();
}

}  // namespace detail

PenetrationResult penetration(const PlacedShape& a, const PlacedShape& b, const GjkResult& gjk,
                              const PenetrationOptions& options) {
  PenetrationResult result;
  result.point_a = gjk.point_a;
  result.point_b = gjk.point_b;
  // Scratch of fixed size on the stack (about 50 kB): no allocation.
  detail::ExpandingPolytope polytope;
  std::array<SupportVertex, 4> start;
  int n = gjk.simplex.size;
  for (int i = 0; i < n; ++i)
    start[static_cast<std::size_t>(i)] = gjk.simplex.vertex[static_cast<std::size_t>(i)];
  const double scale = a.shape.boundingRadius() + b.shape.boundingRadius();
  const double flat = 1e-12 * (1.0 + scale);
  // Complete the simplex to a tetrahedron that spans A - B, searching across its affine hull.
  while (n < 4) {
    std::array<Eigen::Vector3d, 6> directions;
    int count = 0;
    if (n == 1) {
      for (int k = 0; k < 3; ++k) {
        directions[static_cast<std::size_t>(count++)] = Eigen::Vector3d::Unit(k);
        directions[static_cast<std::size_t>(count++)] = -Eigen::Vector3d::Unit(k);
      }
    } else if (n == 2) {
      const Eigen::Vector3d d = start[1].w - start[0].w;
      const Eigen::Vector3d u1 = detail::anyOrthogonal(d), u2 = d.normalized().cross(u1);
      directions = {u1, -u1, u2, -u2, u1, u1};
      count = 4;
    } else {
      const Eigen::Vector3d nrm = (start[1].w - start[0].w).cross(start[2].w - start[0].w);
      const Eigen::Vector3d u = nrm.squaredNorm() > 0.0
                                    ? nrm.normalized()
                                    : detail::anyOrthogonal(start[1].w - start[0].w);
      directions = {u, -u, u, u, u, u};
      count = 2;
    }
    bool grown = false;
    for (int i = 0; i < count && !grown; ++i) {
      const Eigen::Vector3d& u = directions[static_cast<std::size_t>(i)];
      const SupportVertex w = detail::differenceSupport(a, b, u);
      // Reach beyond the current hull along u (for n == 1, beyond the single point).
      if (u.dot(w.w - start[0].w) > flat) {
        start[static_cast<std::size_t>(n++)] = w;
        grown = true;
      }
    }
    if (!grown) {  // A - B has no extent across: the origin is on its boundary
      result.normal = directions[0];
      result.depth = 0.0;
      result.converged = true;
      return result;
    }
  }
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& v : start) {
    polytope.addVertex(v);
    centroid += 0.25 * v.w;
  }
  polytope.setInterior(centroid);
  polytope.addFace(0, 1, 2);
  polytope.addFace(0, 3, 1);
  polytope.addFace(0, 2, 3);
  polytope.addFace(1, 3, 2);

  // The least support value seen along a face normal: an upper bound of the depth that a
  // translation along that normal achieves, so that the depth reported is never too small.
  double upper = std::numeric_limits<double>::infinity();
  Eigen::Vector3d upper_normal = Eigen::Vector3d::UnitX();
  SupportVertex upper_vertex = start[0];
  int best_face = -1;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    best_face = polytope.nearestFace();
    if (best_face < 0) break;
    const auto& f = polytope.face(best_face);
    const SupportVertex w = detail::differenceSupport(a, b, f.normal);
    const double support = f.normal.dot(w.w);
    if (support < upper) {
      upper = support;
      upper_normal = f.normal;
      upper_vertex = w;
    }
    result.gap = upper - f.distance;
    if (support - f.distance <= options.tolerance) {
      // Closed on this face: report its own normal and support value.
      result.converged = true;
      result.gap = support - f.distance;
      upper = support;
      upper_normal = f.normal;
      break;
    }
    if (polytope.full()) break;
    polytope.expand(w);
    best_face = -1;
  }
  if (best_face < 0 || !(upper < std::numeric_limits<double>::infinity())) {
    // No face with an area to search from (not met in the tests): depth 0 with a bound that
    // covers any depth the two cores can have.
    result.converged = false;
    result.gap = 2.0 * scale;
    return result;
  }
  result.depth = std::max(upper, 0.0);
  result.normal = upper_normal;
  if (!result.converged) {
    // Not closed (a curved contact, e.g. coaxial cylinders): the support points along the best
    // normal, which realise the reported (conservative) depth exactly.
    result.point_a = upper_vertex.a;
    result.point_b = upper_vertex.b;
    return result;
  }
  // Closed: the origin's projection on the nearest face, in barycentric coordinates, gives
  // witness points in the middle of a contact patch rather than at one of its corners.
  const auto& f = polytope.face(best_face);
  const Eigen::Vector3d p = f.distance * f.normal;
  const SupportVertex& A = polytope.vertex(f.v[0]);
  const SupportVertex& B = polytope.vertex(f.v[1]);
  const SupportVertex& C = polytope.vertex(f.v[2]);
  const Eigen::Vector3d ab = B.w - A.w, ac = C.w - A.w, ap = p - A.w;
  const double d00 = ab.dot(ab), d01 = ab.dot(ac), d11 = ac.dot(ac);
  const double d20 = ap.dot(ab), d21 = ap.dot(ac);
  const double den = d00 * d11 - d01 * d01;
  double v = 0.0, w = 0.0;
  if (den > 0.0) {
    v = (d11 * d20 - d01 * d21) / den;
    w = (d00 * d21 - d01 * d20) / den;
  }
  const double u = 1.0 - v - w;
  result.point_a = u * A.a + v * B.a + w * C.a;
  result.point_b = u * A.b + v * B.b + w * C.b;
  return result;
}

}  // namespace collision
}  // namespace wbik
