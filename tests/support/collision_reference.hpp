#pragma once
// Test references for collision distances that share nothing with GJK or EPA: the signed
// distance as an optimisation over directions, sd = -min_{|u| = 1} (h_A(u) + h_B(-u)), h the
// shapes' support functions (for apart shapes this is the separating-plane gap, for overlapping
// ones the smallest separating translation), sampled densely, plus the candidate directions where
// the minimum of polyhedral parts sits (face normals, edge x edge, axes), then refined locally.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "wbik/collision/shape.hpp"
#include "wbik/collision/support.hpp"

namespace wbik_test {

/// h_A(u) + h_B(-u) for a unit u: minus the signed gap of the pair along u.
inline double supportSum(const wbik::collision::Shape& a, const Eigen::Isometry3d& pose_a,
                         const wbik::collision::Shape& b, const Eigen::Isometry3d& pose_b,
                         const Eigen::Vector3d& u) {
  const wbik::collision::PlacedShape pa{a, pose_a}, pb{b, pose_b};
  return pa.supportValue(u) + pb.supportValue(-u);
}

/// Unit directions on a Fibonacci sphere.
inline std::vector<Eigen::Vector3d> sphereDirections(int n) {
  std::vector<Eigen::Vector3d> d;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z);
    d.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return d;
}

/// Directions where the minimum of the support sum may sit for the shapes' flat parts.
inline std::vector<Eigen::Vector3d> candidateDirections(const Eigen::Isometry3d& pose_a,
                                                        const Eigen::Isometry3d& pose_b) {
  std::vector<Eigen::Vector3d> axes_a, axes_b, out;
  for (int k = 0; k < 3; ++k) {
    axes_a.push_back(pose_a.linear().col(k));
    axes_b.push_back(pose_b.linear().col(k));
  }
  for (const auto* axes : {&axes_a, &axes_b})
    for (const auto& n : *axes)
      out.push_back(n);
  for (const auto& x : axes_a)
    for (const auto& y : axes_b)
      if (x.cross(y).norm() > 1e-9) out.push_back(x.cross(y).normalized());
  const Eigen::Vector3d c = pose_b.translation() - pose_a.translation();
  if (c.norm() > 0.0) out.push_back(c.normalized());
  const std::size_t n = out.size();
  for (std::size_t i = 0; i < n; ++i)
    out.push_back(-out[i]);
  return out;
}

/// The reference signed distance (an upper bound of min over u, so a lower bound of nothing: it
/// is compared with a tolerance).
inline double referenceSignedDistance(const wbik::collision::Shape& a,
                                      const Eigen::Isometry3d& pose_a,
                                      const wbik::collision::Shape& b,
                                      const Eigen::Isometry3d& pose_b, int samples = 2000) {
  static const std::vector<Eigen::Vector3d> sphere = sphereDirections(samples);
  std::vector<Eigen::Vector3d> dirs = candidateDirections(pose_a, pose_b);
  dirs.insert(dirs.end(), sphere.begin(), sphere.end());
  auto f = [&](const Eigen::Vector3d& u) { return supportSum(a, pose_a, b, pose_b, u); };
  std::vector<std::pair<double, Eigen::Vector3d>> scored;
  for (const auto& u : dirs)
    scored.emplace_back(f(u), u);
  std::sort(scored.begin(), scored.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  double best = scored.front().first;
  // Smooth parts: compass search on the sphere from the best few starts, halving the step.
  for (std::size_t s = 0; s < std::min<std::size_t>(8, scored.size()); ++s) {
    Eigen::Vector3d u = scored[s].second;
    double value = scored[s].first;
    for (double step = 0.05; step > 1e-10; step *= 0.5) {
      bool improved = true;
      while (improved) {
        improved = false;
        const Eigen::Vector3d e1 = u.unitOrthogonal(), e2 = u.cross(e1);
        for (int k = 0; k < 16 && !improved; ++k) {
          const double angle = 2.0 * M_PI * k / 16.0;
          const Eigen::Vector3d v =
              (u + step * (std::cos(angle) * e1 + std::sin(angle) * e2)).normalized();
          const double fv = f(v);
          if (fv < value - 1e-15) {
            value = fv;
            u = v;
            improved = true;
          }
        }
      }
    }
    best = std::min(best, value);
  }
  // Ridges: f has kinks on the great circles orthogonal to the shapes' axes (where a box's or
  // a segment's support point jumps); minima on them are found by a 1-D search along each.
  for (const Eigen::Isometry3d* pose : {&pose_a, &pose_b})
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d axis = pose->linear().col(k);
      const Eigen::Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
      auto g = [&](double t) { return f(std::cos(t) * e1 + std::sin(t) * e2); };
      const int n = 600;
      std::vector<std::pair<double, double>> grid;
      for (int i = 0; i < n; ++i)
        grid.emplace_back(g(2.0 * M_PI * i / n), 2.0 * M_PI * i / n);
      std::sort(grid.begin(), grid.end());
      for (std::size_t s = 0; s < 4; ++s) {
        double lo = grid[s].second - 2.0 * M_PI / n, hi = grid[s].second + 2.0 * M_PI / n;
        const double r = 0.5 * (std::sqrt(5.0) - 1.0);
        double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo), f1 = g(x1), f2 = g(x2);
        while (hi - lo > 1e-13) {
          if (f1 < f2) {
            hi = x2, x2 = x1, f2 = f1, x1 = hi - r * (hi - lo), f1 = g(x1);
          } else {
            lo = x1, x1 = x2, f1 = f2, x2 = lo + r * (hi - lo), f2 = g(x2);
          }
        }
        best = std::min({best, grid[s].first, f1, f2});
      }
    }
  return -best;
}

inline Eigen::Isometry3d randomPose(std::mt19937& rng, double extent) {
  std::uniform_real_distribution<double> u(-extent, extent);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.toRotationMatrix();
  pose.translation() << u(rng), u(rng), u(rng);
  return pose;
}

/// A random shape of the given type, sizes in [0.05, 0.5] m.
inline wbik::collision::Shape randomShape(wbik::collision::ShapeType type, std::mt19937& rng) {
  std::uniform_real_distribution<double> s(0.05, 0.5);
  using wbik::collision::Shape;
  switch (type) {
    case wbik::collision::ShapeType::Sphere:
      return Shape::sphere(s(rng));
    case wbik::collision::ShapeType::Capsule:
      return Shape::capsule(s(rng), 2.0 * s(rng));
    case wbik::collision::ShapeType::Box:
      return Shape::box(Eigen::Vector3d(2.0 * s(rng), 2.0 * s(rng), 2.0 * s(rng)));
    case wbik::collision::ShapeType::Cylinder:
      return Shape::cylinder(s(rng), 2.0 * s(rng));
  }
  return Shape::sphere(0.1);
}

inline const std::vector<wbik::collision::ShapeType>& allShapeTypes() {
  static const std::vector<wbik::collision::ShapeType> types = {
      wbik::collision::ShapeType::Sphere, wbik::collision::ShapeType::Capsule,
      wbik::collision::ShapeType::Box, wbik::collision::ShapeType::Cylinder};
  return types;
}

}  // namespace wbik_test
