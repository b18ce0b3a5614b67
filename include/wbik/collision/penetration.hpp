#pragma once
// Penetration depth of two overlapping cores by the expanding polytope algorithm (EPA, van den
// Bergen 2001): grow a polytope inside the Minkowski difference A - B toward the boundary point
// nearest the origin. The nearest face's distance is a lower bound of the depth, the support value
// along its normal an upper bound; the loop stops when they agree to the tolerance, and the upper
// bound is reported (conservative: never less than the true depth). Starts from GJK's final
// simplex. Fixed capacity, no allocation; when the capacity runs out the best bracket so far is
// returned (with its width in `gap`).

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>

#include "wbik/collision/gjk.hpp"

namespace wbik::collision {

struct PenetrationOptions {
  double tolerance = 1e-9;  // metres, on the depth
  int max_iterations = 200;
};

struct PenetrationResult {
  /// >= 0: a translation of B by depth * normal separates the shapes, and none shorter than
  /// depth - gap does.
  double depth = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  // unit, from A toward B
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();  // normal . (point_a - point_b) ~ depth
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();
  double gap = 0.0;  // upper minus lower bound of the depth when the loop stopped
  bool converged = false;
};

namespace detail {

class ExpandingPolytope {
 public:
  static constexpr int kMaxVertices = 160;
  static constexpr int kMaxFaces = 2 * kMaxVertices;

  struct Face {
    std::array<int, 3> v;
    Eigen::Vector3d normal;  // unit, outward
    double distance;         // normal . vertex: the origin's distance to the face's plane
    bool alive;
  };

  int addVertex(const SupportVertex& s);
  const SupportVertex& vertex(int i) const { return vertex_[static_cast<std::size_t>(i)]; }
  int numVertices() const { return num_vertices_; }
  bool full() const;

  void setInterior(const Eigen::Vector3d& p) { interior_ = p; }

  /// Adds face (i, j, k) oriented away from the interior point; false if it has no area.
  bool addFace(int i, int j, int k);

  int nearestFace() const;
  const Face& face(int i) const { return face_[static_cast<std::size_t>(i)]; }

  /// Adds vertex w: removes every face w sees and closes the hole with faces to w.
  void expand(const SupportVertex& w);

 private:
  // An edge shared by two removed faces (met once in each direction) is inside the hole.
  void addHorizonEdge(int from, int to);
  void compact();

  std::array<SupportVertex, kMaxVertices> vertex_;
  std::array<Face, kMaxFaces> face_;
  std::array<std::array<int, 2>, 3 * kMaxFaces> edge_;
  Eigen::Vector3d interior_ = Eigen::Vector3d::Zero();
  int num_vertices_ = 0, num_faces_ = 0, num_edges_ = 0;
};

/// A unit vector orthogonal to the unit-or-not vector d.
Eigen::Vector3d anyOrthogonal(const Eigen::Vector3d& d);

}  // namespace detail

/// Depth, normal and witness points of two overlapping cores, from GJK's result on them. If A - B
/// is flat (a zero-thickness core against another), the depth is 0 across the flat direction.
PenetrationResult penetration(const PlacedShape& a, const PlacedShape& b, const GjkResult& gjk,
                              const PenetrationOptions& options = {});

}  // namespace wbik::collision
