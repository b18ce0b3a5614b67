#include "wbik/collision/segment_closest_points.hpp"

#include <Eigen/Core>
#include <algorithm>

namespace wbik {

namespace collision {

SegmentClosestPoints segmentClosestPoints(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                                          const Eigen::Vector3d& p2, const Eigen::Vector3d& q2) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  // Lengths below this (squared, relative to the pair's scale) count as points.
  const double tiny = 1e-300 + 1e-28 * (a + e + r.squaredNorm());
  double s = 0.0, t = 0.0;
  if (a <= tiny && e <= tiny) {
    // Both points.
  } else if (a <= tiny) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= tiny) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denominator = a * e - b * b;  // >= 0; 0 for parallel segments
      // Parallel (to rounding): start from s = 0; the clamped re-solves below pick the pair.
      s = denominator > 1e-14 * a * e ? std::clamp((b * f - c * e) / denominator, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return {p1 + s * d1, p2 + t * d2, s, t};
}

}  // namespace collision
}  // namespace wbik
