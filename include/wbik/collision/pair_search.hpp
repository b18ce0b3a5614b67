#pragma once
// Distances of a CollisionModel's pairs at one configuration, with the broad phase: a pair of
// groups (the shapes of one frame, or one obstacle) is skipped when their bounding spheres are at
// least the cut-off apart, and a pair of shapes when their own bounding spheres are. Both tests
// are exact lower bounds of the distance, so the result equals checking every pair.

#include <Eigen/Geometry>
#include <limits>
#include <vector>

#include "wbik/collision/collision_model.hpp"
#include "wbik/collision/pair_distance.hpp"

namespace wbik::collision {

namespace detail {

Eigen::Vector3d groupCenter(const CollisionModel& model, const ShapeGroup& g,
                            const std::vector<Eigen::Isometry3d>& frame_poses);

/// Shared loop: cutoff() is read before each test, so that it may shrink as pairs are found.
template <typename Cutoff, typename Visit>
int searchPairs(const CollisionModel& model, const std::vector<Eigen::Isometry3d>& frame_poses,
                bool broad_phase, Cutoff&& cutoff, Visit&& visit, const DistanceOptions& options) {
  int checked = 0;
  const auto& shapes = model.shapes();
  const auto& pairs = model.pairs();
  for (const GroupPair& gp : model.groupPairs()) {
    if (broad_phase) {
      const ShapeGroup& A = model.groups()[static_cast<std::size_t>(gp.first_group)];
      const ShapeGroup& B = model.groups()[static_cast<std::size_t>(gp.second_group)];
      const double gap =
          (groupCenter(model, A, frame_poses) - groupCenter(model, B, frame_poses)).norm() -
          A.radius - B.radius;
      if (gap >= cutoff()) continue;
    }
    for (int p = gp.begin; p < gp.end; ++p) {
      const CollisionPair& pair = pairs[static_cast<std::size_t>(p)];
      const GeometryObject& a = shapes[static_cast<std::size_t>(pair.first)];
      const GeometryObject& b = shapes[static_cast<std::size_t>(pair.second)];
      const Eigen::Isometry3d pose_a = shapePose(a, frame_poses),
                              pose_b = shapePose(b, frame_poses);
      if (broad_phase && (pose_a.translation() - pose_b.translation()).norm() -
                                 a.shape.boundingRadius() - b.shape.boundingRadius() >=
                             cutoff())
        continue;
      ++checked;
      const DistanceResult r = distance(a.shape, pose_a, b.shape, pose_b, options);
      if (r.distance < cutoff()) visit(p, r);
    }
  }
  return checked;
}

}  // namespace detail

/// Calls visit(pair_index, const DistanceResult&) for every pair closer than `cutoff` (signed
/// distance), at the frame poses of forward kinematics (Data::frame_pose). Returns how many pair
/// distances were computed. `broad_phase = false` computes all of them (for tests). No allocation.
template <typename Visit>
int forEachPairCloserThan(const CollisionModel& model,
                          const std::vector<Eigen::Isometry3d>& frame_poses, double cutoff,
                          Visit&& visit, bool broad_phase = true,
                          const DistanceOptions& options = {}) {
  return detail::searchPairs(
      model, frame_poses, broad_phase, [cutoff] { return cutoff; }, visit, options);
}

struct ClosestPair {
  int pair = -1;          // index into CollisionModel::pairs(); -1 when there are no pairs
  DistanceResult result;  // distance +infinity when there are no pairs
  int checked = 0;        // pair distances computed
};

/// The pair with the least signed distance. The broad phase skips groups no closer than the best
/// pair found so far.
ClosestPair closestPair(const CollisionModel& model,
                        const std::vector<Eigen::Isometry3d>& frame_poses, bool broad_phase = true,
                        const DistanceOptions& options = {});

}  // namespace wbik::collision
