#include "wbik/collision/pair_search.hpp"

#include <Eigen/Geometry>
#include <limits>
#include <vector>

#include "wbik/collision/collision_model.hpp"
#include "wbik/collision/pair_distance.hpp"

namespace wbik {

namespace collision {

namespace detail {

Eigen::Vector3d groupCenter(const CollisionModel& model, const ShapeGroup& g,
                            const std::vector<Eigen::Isometry3d>& frame_poses) {
  if (g.frame < 0)
    return model.shapes()[static_cast<std::size_t>(g.shapes.front())].placement * g.center;
  return frame_poses[static_cast<std::size_t>(g.frame)] * g.center;
}

}  // namespace detail

ClosestPair closestPair(const CollisionModel& model,
                        const std::vector<Eigen::Isometry3d>& frame_poses, bool broad_phase,
                        const DistanceOptions& options) {
  ClosestPair best;
  best.result.distance = std::numeric_limits<double>::infinity();
  best.checked = detail::searchPairs(
      model, frame_poses, broad_phase, [&best] { return best.result.distance; },
      [&best](int p, const DistanceResult& r) {
        best.pair = p;
        best.result = r;
      },
      options);
  return best;
}

}  // namespace collision
}  // namespace wbik
