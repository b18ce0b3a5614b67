#include "wbik/collision_constraint.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "wbik/collision/distance_derivative.hpp"
#include "wbik/collision/pair_search.hpp"

namespace wbik {

CollisionConstraint::CollisionConstraint(const Model& model, collision::CollisionModel collision,
                                         CollisionConstraintOptions options)
    : collision_(std::move(collision)), options_(options), model_id_(model.id()) {
  const auto& o = options_;
  if (!(o.safety_distance >= 0.0) || !std::isfinite(o.safety_distance))
    throw std::invalid_argument(
        "CollisionConstraint: safety_distance must be finite and >= 0 (metres)");
  if (!(o.influence_distance > o.safety_distance) || !std::isfinite(o.influence_distance))
    throw std::invalid_argument(
        "CollisionConstraint: influence_distance must be finite and > safety_distance");
  if (!(o.approach_speed > 0.0) || !std::isfinite(o.approach_speed))
    throw std::invalid_argument("CollisionConstraint: approach_speed must be finite and > 0 (m/s)");
  if (o.max_pairs < 1 || o.max_pairs > 1024)
    throw std::invalid_argument("CollisionConstraint: max_pairs must be in [1, 1024]");
  if (collision_.frameNames().size() != static_cast<std::size_t>(model.numFrames()))
    throw std::invalid_argument(
        "CollisionConstraint: the collision model was built for another model");
  frames_ = collision_.framesWithShapes();
  const auto capacity = static_cast<std::size_t>(o.max_pairs);
  pairs_.assign(capacity, -1);
  results_.assign(capacity, collision::DistanceResult{});
  gradients_.setZero(model.nv(), o.max_pairs);
  bounds_.setZero(o.max_pairs);
  linear_.assign(collision_.shapes().size(), Eigen::Vector3d::Zero());
  angular_.assign(collision_.shapes().size(), Eigen::Vector3d::Zero());
}

bool CollisionConstraint::setObstacleVelocity(int shape, const Eigen::Vector3d& linear,
                                              const Eigen::Vector3d& angular) {
  const auto& shapes = collision_.shapes();
  if (shape < 0 || shape >= static_cast<int>(shapes.size()) ||
      shapes[static_cast<std::size_t>(shape)].frame >= 0 || !linear.allFinite() ||
      !angular.allFinite())
    return false;
  linear_[static_cast<std::size_t>(shape)] = linear;
  angular_[static_cast<std::size_t>(shape)] = angular;
  return true;
}

bool CollisionConstraint::setObstaclePose(int shape, const Eigen::Isometry3d& pose) {
  return collision_.setObstaclePose(shape, pose);
}

double CollisionConstraint::velocityBound(double distance, double dt,
                                          const CollisionConstraintOptions& o) {
  const double rate =
      std::min(o.approach_speed / (o.influence_distance - o.safety_distance), 1.0 / dt);
  return -rate * (distance - o.safety_distance);
}

int CollisionConstraint::update(const Model& model, const Data& data, double dt) {
  rows_ = 0;
  closest_row_ = -1;
  const int capacity = options_.max_pairs;
  // Keep the `capacity` closest pairs: a new pair replaces the farthest kept one.
  collision::forEachPairCloserThan(
      collision_, data.frame_pose, options_.influence_distance,
      [&](int p, const collision::DistanceResult& r) {
        int slot = rows_;
        if (rows_ == capacity) {
          slot = 0;
          for (int k = 1; k < capacity; ++k)
            if (results_[static_cast<std::size_t>(k)].distance >
                results_[static_cast<std::size_t>(slot)].distance)
              slot = k;
          if (!(r.distance < results_[static_cast<std::size_t>(slot)].distance)) return;
        } else {
          ++rows_;
        }
        pairs_[static_cast<std::size_t>(slot)] = p;
        results_[static_cast<std::size_t>(slot)] = r;
      });
  const auto& shapes = collision_.shapes();
  const auto& pairs = collision_.pairs();
  for (int k = 0; k < rows_; ++k) {
    const collision::DistanceResult& r = results_[static_cast<std::size_t>(k)];
    const collision::CollisionPair& pair =
        pairs[static_cast<std::size_t>(pairs_[static_cast<std::size_t>(k)])];
    auto g = gradients_.col(k);
    g.setZero();
    collision::addPointDistanceDerivative(model, data,
                                          shapes[static_cast<std::size_t>(pair.second)].frame,
                                          r.point_b, r.normal, 1.0, g);
    collision::addPointDistanceDerivative(model, data,
                                          shapes[static_cast<std::size_t>(pair.first)].frame,
                                          r.point_a, r.normal, -1.0, g);
    // d = n . (p_b - p_a): an obstacle's own motion changes it by +-n . v(p).
    double closing = 0.0;
    for (const int shape : {pair.first, pair.second}) {
      const collision::GeometryObject& g = shapes[static_cast<std::size_t>(shape)];
      if (g.frame >= 0) continue;
      const std::size_t u = static_cast<std::size_t>(shape);
      const Eigen::Vector3d& p = shape == pair.second ? r.point_b : r.point_a;
      const Eigen::Vector3d v = linear_[u] + angular_[u].cross(p - g.placement.translation());
      closing += (shape == pair.second ? 1.0 : -1.0) * r.normal.dot(v);
    }
    bounds_[k] = velocityBound(r.distance, dt, options_) - closing;
    if (closest_row_ < 0 || r.distance < results_[static_cast<std::size_t>(closest_row_)].distance)
      closest_row_ = k;
  }
  return rows_;
}

void CollisionConstraint::framesRead(std::vector<int>& frames) const {
  frames.insert(frames.end(), frames_.begin(), frames_.end());
}

}  // namespace wbik
