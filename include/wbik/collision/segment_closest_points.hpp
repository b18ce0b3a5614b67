#pragma once
// The closest points of two segments (each possibly a single point), exact up to rounding and
// finite for parallel, crossing and zero-length segments. The core of every sphere and capsule
// pair distance.

#include <Eigen/Core>
#include <algorithm>

namespace wbik::collision {

struct SegmentClosestPoints {
  Eigen::Vector3d on_first;   // p1 + s (q1 - p1)
  Eigen::Vector3d on_second;  // p2 + t (q2 - p2)
  double s = 0.0, t = 0.0;
};

/// Minimises |p1 + s (q1 - p1) - p2 - t (q2 - p2)| over s, t in [0, 1]. Parallel segments have a
/// whole family of closest pairs; one of them is returned, chosen continuously from the inputs.
SegmentClosestPoints segmentClosestPoints(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                                          const Eigen::Vector3d& p2, const Eigen::Vector3d& q2);

}  // namespace wbik::collision
